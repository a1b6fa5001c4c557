// SPDX-License-Identifier: BSD-3-Clause
// The window-free renderer core on exact properties and closed forms:
// - the rasterizer covers each pixel centre of a shared-edge mesh exactly once (watertight),
//   its pixel-centre bounds the ceil / floor of a coordinate of either sign;
// - a homogeneous slab of physical thickness L, meshed with strongly non-uniform warped cells,
//   composites in Physical mode to 1 - (1 - a)^(ds/u) at every covered pixel within 1%, ds the
//   path length of the pixel's ray through the slab (parallel and perspective);
// - so it does with the sheets' steps by flatness (the default) and with one step per pixel;
// - so it does at extreme zoom (view angles of 0.05 and 0.0005 degrees: every cell thousands of
//   pixels wide, rendered in tiles over the image), with the work per cell bounded by the
//   pixels it covers and the faces beyond the image skipped (no pixel centre in their control
//   points' screen box);
// - opaque depth in the middle of the slab cuts the path there;
// - a single cell in PerLayer mode composites to alpha_voxel, with the thickness N to
//   1 - (1 - a)^(1/N); None composites its segments at the raw opacity;
// - a cell whose data lie within SheetDataTolerance of the range, or in Physical opacity of an
//   affine function of position, has one segment per ray where SheetFraction would give it
//   several, and those several where not, and in None mode (whose image counts them) either way;
// - a cell whose face bulges towards the viewer with a flat projection and homogeneous data
//   (parallel view) composites to the closed form of its path length (the faces' depth term);
// - a face shared by two cells is computed once (the second takes the first's fragments), with
//   the image the same bit for bit, also when the store of kept faces overflows, and not given
//   back under another transfer function, another frame or context (the store keeps a key's
//   common part once, and forgets its faces beyond the contexts it holds);
// - a frame set up again keeps its rays' factors only for the same size and projection (its
//   depth row aside): its factors and cleared image are a fresh frame's bit for bit after any
//   sequence of set-ups;
// - the screen box of a cell's world box holds that of its control points, no nearer;
// - deferred mode (visibility cycles) gives the direct image bit for bit on cells already in
//   order, also when its fragment store overflows and composites in batches;
// - a data interval the transfer function calls transparent looks up opacity 0 and
//   ln(1 - a) = 0 everywhere in it (double and float lookups), and only such intervals are
//   (near the data range's ends, at large offsets, and with NaN or infinite bounds);
// - the largest extinction over a data interval bounds every lookup in it and is the largest of
//   the entries spanning it, for tables of any size;
// - how far the table departs from linear over a data interval (Nonlinearity) bounds every
//   lookup's distance from the chord there, 0 on a linear table, within 2x across a kink;
// - a cell whose faces the renderer finds all one quad at once (QuadFaces) gives the image of
//   the faces' own step analysis bit for bit, in every opacity mode, with the faces' depth term
//   binding or not, shared by id or by net or not at all;
// - the faces' fragments take the data of their patch at their centres (a box cell with
//   bicubic data across its flat faces, in the 8 orientations of its net), with the faces
//   found one quad at once or not.
#include "bvCatmullRom.h"
#include "bvCellRenderer.h"
#include "bvRasterizer.h"
#include "bvSlabScene.h"
#include "bvTestUtilities.h"

#include <glm/gtc/matrix_transform.hpp>

#include <limits>
#include <vector>

namespace
{
using bvtest::EyeZ;
using bvtest::Fovy;
using bvtest::SetupTopCamera;
const double L = bvtest::SlabL, UnitDistance = 0.5, Alpha = 0.3;
const int N = bvtest::SlabN;

// The shared slab with a homogeneous scalar.
double Node(int i, int j, int k, int ch)
{
  return ch < 3 ? bvtest::SlabNode(i, j, k, ch) : 0.5;
}

// The shared slab with a scalar that varies from node to node, neither flat nor affine in any
// cell: under a constant table the image is the homogeneous slab's, and the sheets keep their
// fraction per pixel (SheetFraction), which the zoomed slab's bound on the work needs.
double VaryingNode(int i, int j, int k, int ch)
{
  return ch < 3 ? bvtest::SlabNode(i, j, k, ch) : 0.5 + 0.4 * std::sin(1.3 * i + 0.7 * j * k);
}

// The shared slab with its x as the scalar (a colour ramp across it).
double SlabXNode(int i, int j, int k, int ch)
{
  return bvtest::SlabNode(i, j, k, ch < 3 ? ch : 0);
}

// Pixels of two frames of the same size whose colour or opacity differ in any bit.
int PixelsDiffering(const bv::Frame& x, const bv::Frame& y)
{
  int differ = 0;
  for (size_t i = 0; i < x.Color.size(); ++i)
  {
    const bv::Pixel& a = x.Color[i];
    const bv::Pixel& b = y.Color[i];
    differ += a.R != b.R || a.G != b.G || a.B != b.B || a.A != b.A;
  }
  return differ;
}

// World (x, y) of pixel (px, py)'s ray at height z.
glm::dvec2 RayAt(bool parallel, int size, int px, int py, double z, double fovy = Fovy)
{
  const double nx = 2.0 * (px + 0.5) / size - 1.0, ny = 2.0 * (py + 0.5) / size - 1.0;
  const double half = parallel ? 0.6 : (EyeZ - z) * std::tan(glm::radians(fovy) / 2);
  return glm::dvec2(0.5 + nx * half, 0.5 + ny * half);
}

// f(x, y, u, v) for the pixels of a size^2 parallel top view (SetupTopCamera) whose ray meets
// the square [x0, x0 + side]^2 at (u, v) within [0.02, 0.98]^2, away from its walls.
template <typename F>
void ForSquarePixels(int size, double x0, double side, F&& f)
{
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
    {
      const glm::dvec2 r = RayAt(true, size, x, y, 0.0);
      const double u = (r.x - x0) / side, v = (r.y - x0) / side;
      if (u >= 0.02 && u <= 0.98 && v >= 0.02 && v <= 0.98)
        f(x, y, u, v);
    }
}

bv::TransferFunctionTable Constant(double alpha)
{
  bv::TransferFunctionTable tf;
  tf.Build(2, 0.0, 1.0,
    [alpha](double, float c[4])
    {
      c[0] = c[1] = c[2] = 1.f;
      c[3] = float(alpha);
    });
  return tf;
}

// A colour ramp over [0, 1] (red up, blue down, green constant) at constant opacity.
bv::TransferFunctionTable Ramp(float green, float alpha)
{
  bv::TransferFunctionTable tf;
  tf.Build(64, 0.0, 1.0,
    [green, alpha](double s, float c[4])
    {
      c[0] = float(s);
      c[1] = green;
      c[2] = float(1.0 - s);
      c[3] = alpha;
    });
  return tf;
}

// Renders the slab's cells through renderer, the top layer first (the eye is above) or, with
// backToFront, last; node gives the nodes' channels.
template <typename NodeFn>
void RenderSlabCells(bv::CellRenderer& renderer, NodeFn&& node, const bv::TransferFunctionTable& tf,
  const bv::RenderSettings& settings, bv::Frame& frame, bv::RenderStatistics& stats,
  bool backToFront = false, bool faceIds = false, int layers = N - 1)
{
  const int dims[3] = { N, N, N };
  std::vector<double> ctrl(64 * 4), scratch;
  auto ok = [](int, int, int) { return true; };
  for (int layer = 0; layer < layers; ++layer)
    for (int cj = 0; cj < N - 1; ++cj)
      for (int ci = 0; ci < N - 1; ++ci)
      {
        const int ck = backToFront ? layer : N - 2 - layer;
        bv::GridCellControlPoints(
          dims, ci, cj, ck, 4, 1.0, nullptr, node, ok, ctrl.data(), scratch);
        // The faces' ids: 6 c + f of the lower cell c of the two (the mapper's numbering).
        const int ijk[3] = { ci, cj, ck };
        const int64_t stride[3] = { 1, N - 1, (N - 1) * (N - 1) };
        const int64_t c = ci + stride[1] * cj + stride[2] * ck;
        int64_t ids[6];
        for (int f = 0; f < 6; ++f)
        {
          const int axis = f / 2;
          const bool up = (f & 1) != 0;
          if (up ? ijk[axis] + 1 >= N - 1 : ijk[axis] == 0)
            ids[f] = bv::CellRenderer::NotShared;
          else
            ids[f] = up ? 6 * c + f : 6 * (c - stride[axis]) + (f ^ 1);
        }
        BV_CHECK(renderer.RenderCell(ctrl.data(), tf, settings, frame, frame.Bounds(), stats,
                   faceIds ? ids : nullptr),
          "cell %d %d %d", ci, cj, ck);
      }
}

// Returns the faces skipped as covering no pixel centre.
long long RenderSlab(bv::OpacityMode mode, bv::Frame& frame, bv::RenderStatistics& stats,
  double alpha = Alpha, double unitDistance = UnitDistance, int maxSteps = 256,
  bool adaptive = true)
{
  bv::RenderSettings settings;
  settings.Opacity = mode;
  settings.UnitDistance = unitDistance;
  settings.MaxSteps = maxSteps;
  settings.AdaptiveSteps = adaptive;
  bv::CellRenderer renderer;
  RenderSlabCells(renderer, VaryingNode, Constant(alpha), settings, frame, stats);
  return renderer.EmptyFaces;
}

void TestRasterizerWatertight()
{
  // A warped 7 x 5 vertex mesh with irrational offsets, and vertices exactly on pixel centres.
  const int nu = 6, nv = 4;
  std::vector<bv::RasterVertex> mesh((nu + 1) * (nv + 1));
  for (int q = 0; q <= nv; ++q)
    for (int p = 0; p <= nu; ++p)
    {
      bv::RasterVertex& v = mesh[q * (nu + 1) + p];
      v.Valid = true;
      const bool onCentre = (p + q) % 3 == 0;
      const double x = onCentre ? 2.5 + 3 * p : 2.0 + 3.1 * p + 0.7 * std::sin(1.3 * q + p);
      const double y = onCentre ? 1.5 + 4 * q : 1.0 + 4.05 * q + 0.9 * std::cos(0.7 * p * q);
      bv::SetScreenPosition(v, x, y);
    }
  std::vector<int> count(32 * 32, 0);
  bv::RasterizeMesh(mesh.data(), nu, nv, bv::PixelRect{ 0, 0, 32, 32 },
    [&](int x, int y, float, float, float) { ++count[y * 32 + x]; });
  int once = 0, twice = 0;
  for (int c : count)
  {
    once += c == 1;
    twice += c > 1;
  }
  BV_CHECK(twice == 0, "%d pixel centres owned by two triangles", twice);
  BV_CHECK(once > 250, "only %d pixels covered", once);
  // Interior pixels (well inside the mesh) are all covered: no cracks.
  int holes = 0;
  for (int y = 6; y < 16; ++y)
    for (int x = 5; x < 18; ++x)
      holes += count[y * 32 + x] == 0;
  BV_CHECK(holes == 0, "%d interior pixels not covered", holes);
  // The first and last pixel centres at or beyond a fixed-point coordinate, either sign: the
  // ceil and floor of (v - 1/2 pixel) in pixels (arithmetic shifts in the rasterizer).
  int wrong = 0;
  auto check = [&wrong](int64_t v)
  {
    const double t = (static_cast<double>(v) - bv::SubPixelScale / 2) / bv::SubPixelScale;
    wrong += bv::detail::FirstCentreAtOrAbove(v) != static_cast<int64_t>(std::ceil(t));
    wrong += bv::detail::LastCentreAtOrBelow(v) != static_cast<int64_t>(std::floor(t));
  };
  for (int64_t v = -4 * bv::SubPixelScale - 3; v <= 4 * bv::SubPixelScale + 3; ++v)
    check(v);
  const int64_t guard = static_cast<int64_t>(bv::MaxScreenCoordinate) * bv::SubPixelScale;
  for (int64_t v : { -guard, -guard + 1, guard - 1, guard })
    check(v);
  BV_CHECK(wrong == 0, "%d pixel-centre bounds differ from ceil / floor", wrong);
}

void TestPhysicalSlab(
  bool parallel, bool opaqueMiddle, double fovy = Fovy, int maxSteps = 256, bool adaptive = true)
{
  const int size = fovy < 1.0 ? 64 : 96;
  bv::Frame frame;
  SetupTopCamera(frame, size, parallel, fovy);
  // Opaque geometry at height z = L / 2: view depth EyeZ - L / 2 along the axis.
  const double cut = L / 2;
  if (opaqueMiddle)
    for (auto& d : frame.OpaqueDepth)
      d = float(EyeZ - cut);
  bv::RenderStatistics stats;
  const long long empty =
    RenderSlab(bv::OpacityMode::Physical, frame, stats, Alpha, UnitDistance, maxSteps, adaptive);
  int covered = 0, bad = 0;
  double worst = 0.0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
    {
      // Pixels whose ray stays well inside the slab's footprint (the warped walls excluded).
      const glm::dvec2 top = RayAt(parallel, size, x, y, L, fovy),
                       bottom = RayAt(parallel, size, x, y, 0, fovy);
      if (std::min({ top.x, top.y, bottom.x, bottom.y }) < 0.1 ||
        std::max({ top.x, top.y, bottom.x, bottom.y }) > 0.9)
        continue;
      ++covered;
      const size_t pix = size_t(y) * size + x;
      const double thickness = opaqueMiddle ? L - cut : L;
      const double ds = thickness * frame.RayFactor[pix];
      const double expect = 1.0 - std::pow(1.0 - Alpha, ds / UnitDistance);
      const double err = std::fabs(frame.Color[pix].A - expect) / expect;
      worst = std::max(worst, err);
      bad += err > 0.01 ? 1 : 0;
    }
  BV_CHECK(covered > 1000, "covered pixels %d", covered);
  if (fovy < 1.0)
  {
    // Extreme zoom, each cell thousands of pixels wide: the work per cell is bounded by the
    // pixels it covers (each of at most maxSteps sheets evaluated over the image, not over the
    // cell: maxSteps^3 samples per cell would be 16.7 M at 256).
    const double bound = 2.0 * stats.Cells * double(maxSteps) * size * size;
    BV_CHECK(double(stats.Samples) <= bound, "zoom %g: %lld samples in %lld cells", fovy,
      stats.Samples, stats.Cells);
    std::printf("slab zoomed (view angle %g, %d steps at most): %lld samples in %lld cells\n", fovy,
      maxSteps, stats.Samples, stats.Cells);
  }
  BV_CHECK(bad == 0, "%s%s: %d of %d pixels off 1 - (1 - a)^(ds/u) by more than 1%% (worst %.4f)",
    parallel ? "parallel" : "perspective", opaqueMiddle ? " cut" : "", bad, covered, worst);
  BV_CHECK(worst < 0.01, "worst relative error %.5f", worst);
  std::printf("slab %s%s%s: %d pixels, worst relative error %.2e, %lld samples, %lld faces "
              "covering no pixel centre\n",
    parallel ? "parallel" : "perspective", opaqueMiddle ? " cut" : "",
    adaptive ? "" : " (one step per pixel)", covered, worst, stats.Samples, empty);
  // Zoomed in, the faces beyond the image hold no pixel centre of it: they are skipped (and
  // the closed form above holds without them).
  if (fovy < 1.0)
    BV_CHECK(empty >= 16, "zoomed slab: only %lld faces covering no pixel centre", empty);
  BV_CHECK(stats.Composited > 0 && stats.Cells + stats.Culled == (N - 1) * (N - 1) * (N - 1),
    "statistics: composited %lld cells %lld", stats.Composited, stats.Cells);
  if (opaqueMiddle)
    BV_CHECK(stats.Hidden > 0, "no segment was hidden by the opaque depth");
}

// One cell seen along w (parallel): PerLayer composites to alpha_voxel (with thickness N to
// 1 - (1 - a)^(1/N)); None at the raw table opacity per segment.
void TestSingleCell()
{
  const int dims[3] = { 2, 2, 2 };
  auto node = [](int i, int j, int k, int ch)
  {
    const double v[4] = { 0.2 + 0.6 * i + 0.05 * j, 0.2 + 0.6 * j, 0.6 * k + 0.1 * i, 0.5 };
    return v[ch];
  };
  auto ok = [](int, int, int) { return true; };
  std::vector<double> ctrl(64 * 4), scratch;
  bv::GridCellControlPoints(dims, 0, 0, 0, 4, 1.0, nullptr, node, ok, ctrl.data(), scratch);
  const bv::TransferFunctionTable tf = Constant(Alpha);
  struct Case
  {
    bv::OpacityMode Mode;
    double Thickness;
    double Expect;
  };
  const Case cases[] = { { bv::OpacityMode::PerLayer, 1.0, Alpha },
    { bv::OpacityMode::PerLayer, 2.5, 1.0 - std::pow(1.0 - Alpha, 1.0 / 2.5) } };
  for (const Case& c : cases)
  {
    bv::Frame frame;
    SetupTopCamera(frame, 64, true);
    bv::RenderStatistics stats;
    bv::RenderSettings settings;
    settings.Opacity = c.Mode;
    settings.Thickness = c.Thickness;
    bv::CellRenderer renderer;
    renderer.RenderCell(ctrl.data(), tf, settings, frame, frame.Bounds(), stats);
    int covered = 0, exact = 0;
    double hi = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
      {
        const glm::dvec2 r = RayAt(true, 64, x, y, 0.0);
        const float a = frame.Color[y * 64 + x].A;
        hi = std::max(hi, double(a));
        // Pixels whose ray crosses the top and bottom faces (the sides lean by 0.1 in x).
        if (r.x < 0.35 || r.x > 0.75 || r.y < 0.25 || r.y > 0.75)
          continue;
        ++covered;
        exact += std::fabs(a - c.Expect) < 1e-4;
      }
    BV_CHECK(covered > 100 && exact == covered, "PerLayer N=%.1f: %d of %d pixels at %.4f",
      c.Thickness, exact, covered, c.Expect);
    BV_CHECK(hi <= c.Expect + 1e-4, "PerLayer: a pixel exceeds alpha_voxel: %.5f", hi);
  }
  // None: each segment at the raw opacity; a ray through n segments gets 1 - (1 - a)^n > a.
  {
    bv::Frame frame;
    SetupTopCamera(frame, 64, true);
    bv::RenderStatistics stats;
    bv::RenderSettings settings;
    settings.Opacity = bv::OpacityMode::None;
    settings.SheetsPerDataRange = 0.0;
    bv::CellRenderer renderer;
    // A varying data value gives the cell several sheets.
    std::vector<double> varying = ctrl;
    for (int i = 0; i < 64; ++i)
      varying[4 * i + 3] = (i / 16) / 3.0;
    settings.SheetsPerDataRange = 4.0;
    renderer.RenderCell(varying.data(), tf, settings, frame, frame.Bounds(), stats);
    const float a = frame.Color[32 * 64 + 36].A;
    BV_CHECK(std::fabs(a - (1.0 - std::pow(1.0 - Alpha, 4))) < 1e-4,
      "None: 4 segments of raw %.2f give %.4f, expected %.4f", Alpha, a,
      1.0 - std::pow(1.0 - Alpha, 4));
  }
}
// A leaning cell in a parallel top view (its w rows 16 pixels long on screen: 4 sheets by
// SheetFraction, none by flatness) with data along u (i): in Physical opacity, where every
// segment's data are within SheetDataTolerance of linear and the transfer function is too over
// the cell's data, every ray is one segment (a segment composited per covered pixel): data
// spanning 1/512 of the range, and data affine in position spanning 1/64 (within
// SheetsPerDataRange's 1/32). The sheets stay with data not affine in position (i k), spanning
// more than 1/32, under a narrow opacity peak within the data, in PerLayer and in None, whose
// image depends on the segments (a ray's opacity 1 - (1 - a)^n tells them: every ray through
// the top and bottom faces has 2 segments at least).
void TestFlatDataSheets()
{
  using Mode = bv::OpacityMode;
  struct Case
  {
    double Linear, Twist; // data 0.5 + Linear i + Twist i k
    Mode Opacity;
    bool Peak; // opacity 0.5 over [0.505, 0.509] only, else Alpha everywhere
    bool One;
  };
  const Case cases[] = { { 1.0 / 512, 0.0, Mode::Physical, false, true },
    { 1.0 / 512, 0.0, Mode::PerLayer, false, false }, { 1.0 / 512, 0.0, Mode::None, false, false },
    { 1.0 / 64, 0.0, Mode::Physical, false, true }, { 1.0 / 64, 0.0, Mode::Physical, true, false },
    { 1.0 / 64, 0.0, Mode::PerLayer, false, false },
    { 0.0, 1.0 / 64, Mode::Physical, false, false },
    { 1.0 / 16, 0.0, Mode::Physical, false, false } };
  bv::TransferFunctionTable peak;
  peak.Build(1025, 0.0, 1.0,
    [](double s, float c[4])
    {
      c[0] = c[1] = c[2] = 1.f;
      c[3] = std::fabs(s - 0.507) <= 0.002 ? 0.5f : 0.f;
    });
  const int dims[3] = { 2, 2, 2 };
  for (const Case& c : cases)
  {
    auto node = [&c](int i, int j, int k, int ch)
    {
      const double v[4] = { 0.2 + 0.5 * i + 0.3 * k, 0.25 + 0.5 * j, 0.6 * k,
        0.5 + c.Linear * i + c.Twist * i * k };
      return v[ch];
    };
    auto ok = [](int, int, int) { return true; };
    std::vector<double> ctrl(64 * 4), scratch;
    bv::GridCellControlPoints(dims, 0, 0, 0, 4, 1.0, nullptr, node, ok, ctrl.data(), scratch);
    bv::Frame frame;
    SetupTopCamera(frame, 64, true);
    bv::RenderStatistics stats;
    bv::RenderSettings settings;
    settings.Opacity = c.Opacity;
    settings.UnitDistance = UnitDistance;
    bv::CellRenderer renderer;
    renderer.RenderCell(ctrl.data(), Constant(Alpha), settings, frame, frame.Bounds(), stats);
    if (c.Peak)
    {
      // The same cell's segments under the peak; its pixels from the constant table's image.
      bv::Frame other;
      SetupTopCamera(other, 64, true);
      stats = bv::RenderStatistics();
      renderer.RenderCell(ctrl.data(), peak, settings, other, other.Bounds(), stats);
    }
    int covered = 0, inner = 0, layered = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
      {
        const float a = frame.Color[y * 64 + x].A;
        covered += a > 0.f;
        const glm::dvec2 r = RayAt(true, 64, x, y, 0.0);
        if (r.x < 0.53 || r.x > 0.67 || r.y < 0.3 || r.y > 0.7)
          continue; // not through the top face (x in [0.5, 1]) and the bottom (x in [0.2, 0.7])
        ++inner;
        layered += a > 1.0 - (1.0 - Alpha) * (1.0 - Alpha) - 1e-4;
      }
    const char* mode = c.Opacity == Mode::Physical ? "Physical"
      : c.Opacity == Mode::PerLayer                ? "PerLayer"
                                                   : "None";
    BV_CHECK(
      covered > 500 && (c.One ? stats.Composited == covered : stats.Composited > 2 * covered),
      "%s%s, data 0.5 + %.4f i + %.4f i k: %lld segments over %d pixels, expected %s", mode,
      c.Peak ? " under a peak" : "", c.Linear, c.Twist, stats.Composited, covered,
      c.One ? "one each" : "more than two each");
    BV_CHECK(c.Opacity != Mode::None || (inner > 50 && layered == inner),
      "None: %d of %d pixels of two segments or more", layered, inner);
  }
}
// One cell whose top face bulges towards the viewer in a parallel view, with homogeneous data:
// the face's projection is flat (its control points on a uniform lattice in x, y), its data
// constant and its edges straight, so only the view depth of its inner control points tells its
// chords from the surface (the faces' depth term). Physical mode composites to
// 1 - (1 - a)^(z(u, v)/u) within 0.2% at every pixel of the face's inner lattice,
// z(u, v) = H (1 + h B(u) B(v)), B = 3 u (1 - u) the sum of the two inner cubic Bernstein
// polynomials. Within one inner step of the edges, the strips stitching the lattice to its
// single-chord edges interpolate across that step: there the error is bounded by the surface's
// rise over the step (under 2% here; it was 26% at the centre without the depth term).
void TestBulgedFace()
{
  const double x0 = 0.1, side = 0.8, H = 0.5, h = 0.8;
  std::vector<double> ctrl(64 * 4);
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a)
      {
        double* p = &ctrl[4 * (a + 4 * b + 16 * c)];
        const bool inner = a > 0 && a < 3 && b > 0 && b < 3;
        p[0] = x0 + side * a / 3.0;
        p[1] = x0 + side * b / 3.0;
        p[2] = H * (c / 3.0) * (inner ? 1.0 + h : 1.0);
        p[3] = 0.5;
      }
  const int size = 96;
  bv::Frame frame;
  SetupTopCamera(frame, size, true);
  bv::RenderSettings settings;
  settings.UnitDistance = UnitDistance;
  bv::RenderStatistics stats;
  bv::CellRenderer renderer;
  BV_CHECK(
    renderer.RenderCell(ctrl.data(), Constant(Alpha), settings, frame, frame.Bounds(), stats),
    "bulged cell");
  int covered = 0, inner = 0, bad = 0, badInner = 0;
  double worst = 0.0, worstInner = 0.0;
  ForSquarePixels(size, x0, side,
    [&](int x, int y, double u, double v)
    {
      const double z = H * (1.0 + h * 9.0 * u * (1 - u) * v * (1 - v));
      const double expect = 1.0 - std::pow(1.0 - Alpha, z / UnitDistance);
      const double err = std::fabs(frame.Color[size_t(y) * size + x].A - expect) / expect;
      ++covered;
      worst = std::max(worst, err);
      bad += err > 0.02 ? 1 : 0;
      if (u > 0.05 && u < 0.95 && v > 0.05 && v < 0.95)
      {
        ++inner;
        worstInner = std::max(worstInner, err);
        badInner += err > 2e-3 ? 1 : 0;
      }
    });
  BV_CHECK(
    covered > 3000 && inner > 2800, "bulged face: %d covered pixels, %d inner", covered, inner);
  BV_CHECK(badInner == 0,
    "bulged face: %d of %d inner pixels off 1 - (1 - a)^(z/u) by more than 0.2%% (worst %.4f)",
    badInner, inner, worstInner);
  BV_CHECK(bad == 0, "bulged face: %d of %d pixels off by more than 2%% (worst %.4f)", bad, covered,
    worst);
  std::printf("bulged face: %d pixels, worst relative error %.2e (%.2e on the %d inner ones)\n",
    covered, worst, worstInner, inner);
}
} // namespace

// A face shared by two cells is tessellated and scan-converted once: the second cell takes
// the first one's fragments, found by its control net or by the id both cells give it. The
// image is the same bit for bit as with every face computed by both of its cells, also when
// the store is too small and drops faces or keeps none.
void TestSharedFaces()
{
  const bv::TransferFunctionTable tf = Ramp(0.3f, 0.4f);
  constexpr int Modes = 10;
  bv::Frame frames[Modes];
  long long hits[Modes] = {}, idHits[Modes] = {}, empty[Modes] = {};
  for (int mode = 0; mode < Modes; ++mode)
  {
    // 0: nothing shared; 1-3: by net, stores of every size, 3000 and 40 fragments; 4-6 the
    // same by id; 7-9 an 8-pixel image (faces below MinPixels) with nothing shared, by net,
    // by id.
    const bool small = mode >= 7;
    SetupTopCamera(frames[mode], small ? 8 : 96, false);
    bv::RenderSettings settings;
    settings.UnitDistance = UnitDistance;
    settings.ShareFaces = mode != 0 && mode != 7;
    bv::CellRenderer renderer;
    const int store = small ? 1 : (mode > 3 ? mode - 3 : mode);
    if (store >= 2)
    {
      renderer.Shared.MaxFragments = store == 2 ? 3000 : 40; // 40: only a few faces fit
      renderer.SharedById.MaxFragments = renderer.Shared.MaxFragments;
    }
    bv::RenderStatistics stats;
    RenderSlabCells(renderer, SlabXNode, tf, settings, frames[mode], stats, false,
      (mode > 3 && mode < 7) || mode == 9);
    hits[mode] = renderer.Shared.Hits;
    idHits[mode] = renderer.SharedById.Hits;
    empty[mode] = renderer.EmptyFaces;
  }
  for (int mode = 1; mode < Modes; ++mode)
  {
    if (mode == 7)
      continue;
    const bv::Frame& none = frames[mode < 7 ? 0 : 7];
    const int differ = PixelsDiffering(none, frames[mode]);
    BV_CHECK(differ == 0, "shared faces (store %d): %d pixels differ", mode, differ);
  }
  // The slab's 4 x 4 x 4 cells share 144 faces; rendered layer by layer, each is given back
  // unless its control points' screen box is below SharedFaces::MinPixels (walls seen edge-on
  // from above); smaller stores keep fewer.
  BV_CHECK(hits[0] == 0 && hits[1] > 100 && hits[1] <= 144 && hits[2] > 0 && hits[2] < hits[1] &&
      hits[3] < hits[2] && idHits[0] + idHits[1] + idHits[2] + idHits[3] == 0,
    "faces shared: %lld / %lld / %lld / %lld", hits[0], hits[1], hits[2], hits[3]);
  // By id every shared face is kept whatever its size, and none by net: the 144 but those
  // holding no pixel centre (skipped by both cells: counted twice in EmptyFaces; the slab's
  // boundary faces have none seen from above but its walls).
  const long long inner = 144 - empty[4] / 2;
  BV_CHECK(hits[4] + hits[5] + hits[6] == 0 && idHits[4] >= inner && idHits[4] <= 144 &&
      idHits[5] > 0 && idHits[5] < idHits[4] && idHits[6] < idHits[5],
    "faces shared by id: %lld / %lld / %lld (%lld faces skipped)", idHits[4], idHits[5], idHits[6],
    empty[4]);
  // Small faces: by net only those of MinQuads quads; by id all (a lower bound: a skipped
  // boundary face counts once in EmptyFaces, an inner one twice).
  const long long smallInner = 144 - empty[9] / 2;
  BV_CHECK(hits[8] > 0 && hits[8] < smallInner && idHits[8] == 0 && hits[9] == 0 &&
      idHits[9] >= smallInner && idHits[9] <= 144,
    "small faces shared: %lld by net, %lld by id (%lld faces skipped)", hits[8], idHits[9],
    empty[9]);
  std::printf("shared faces: %lld of 144 by net (%lld with a store of 3000 fragments), %lld by "
              "id (%lld); in an 8-pixel image %lld by net, %lld by id\n",
    hits[1], hits[2], idHits[4], idHits[5], hits[8], idHits[9]);
}

// The ids name a cell's faces in its own parametric axes, which the renderer turns per view
// (the axis most along the ray becomes its sheet axis): seen from two sides and obliquely,
// faces shared by id give the unshared image bit for bit.
void TestSharedFacesOriented()
{
  const bv::TransferFunctionTable tf = Ramp(0.3f, 0.4f);
  const glm::dvec3 centre(0.5, 0.5, 0.4);
  const glm::dvec3 eyes[3] = { { 3.5, 0.5, 0.4 }, { 0.5, -2.5, 0.6 }, { 2.6, -1.9, 2.2 } };
  for (int e = 0; e < 3; ++e)
  {
    const glm::dmat4 view = glm::lookAt(eyes[e], centre, glm::dvec3(0, 0, 1));
    const glm::dmat4 proj = glm::perspective(glm::radians(30.0), 1.0, 0.5, 10.0);
    bv::Frame frames[2];
    long long idHits = 0;
    for (int mode = 0; mode < 2; ++mode)
    {
      frames[mode].Setup(80, 80, view, proj);
      bv::RenderSettings settings;
      settings.UnitDistance = UnitDistance;
      settings.ShareFaces = mode == 1;
      bv::CellRenderer renderer;
      bv::RenderStatistics stats;
      RenderSlabCells(renderer, SlabXNode, tf, settings, frames[mode], stats, false, mode == 1);
      if (mode == 1)
        idHits = renderer.SharedById.Hits;
    }
    const int differ = PixelsDiffering(frames[0], frames[1]);
    BV_CHECK(differ == 0 && idHits > 72,
      "view %d: faces shared by id: %d pixels differ (%lld faces)", e, differ, idHits);
  }
}

// Faces kept by id in one frame and not taken there are not given back in the next (whose
// camera differs, its image size and rectangle the same): the frame's Serial is in the key.
void TestSharedFacesAcrossFrames()
{
  const bv::TransferFunctionTable tf = Ramp(0.3f, 0.4f);
  bv::RenderSettings settings;
  settings.UnitDistance = UnitDistance;
  bv::RenderStatistics stats;
  bv::CellRenderer reused, fresh;
  bv::Frame first, second, alone;
  SetupTopCamera(first, 96, false);
  // The top layer only: the faces to the layer below stay kept.
  RenderSlabCells(reused, SlabXNode, tf, settings, first, stats, false, true, 1);
  SetupTopCamera(second, 96, false, bvtest::Fovy * 0.9);
  SetupTopCamera(alone, 96, false, bvtest::Fovy * 0.9);
  const long long before = reused.SharedById.Hits;
  RenderSlabCells(reused, SlabXNode, tf, settings, second, stats, false, true);
  RenderSlabCells(fresh, SlabXNode, tf, settings, alone, stats, false, true);
  const int differ = PixelsDiffering(alone, second);
  BV_CHECK(differ == 0, "faces kept in the frame before: %d pixels differ", differ);
  BV_CHECK(reused.SharedById.Hits - before == fresh.SharedById.Hits && fresh.SharedById.Hits > 0,
    "faces shared in the second frame: %lld, alone %lld", reused.SharedById.Hits - before,
    fresh.SharedById.Hits);
}

// Faces kept under one transfer function are not given back under another: the depth term
// makes a face's step counts depend on the table's extinction, which the faces' keys do not
// hold (a renderer forgets its kept faces when the table is built anew). The faces keyed by
// their nets, kept by the top layer under a nearly transparent table and the slab then
// rendered under a nearly opaque one: the same image bit for bit as a fresh renderer's.
void TestSharedFacesNewTable()
{
  bv::RenderSettings settings;
  settings.UnitDistance = UnitDistance;
  bv::RenderStatistics stats;
  bv::CellRenderer reused, fresh;
  bv::Frame first, second, alone;
  SetupTopCamera(first, 96, false);
  RenderSlabCells(reused, SlabXNode, Ramp(0.3f, 0.001f), settings, first, stats, false, false, 1);
  SetupTopCamera(second, 96, false);
  SetupTopCamera(alone, 96, false);
  const bv::TransferFunctionTable opaque = Ramp(0.3f, 0.9f);
  RenderSlabCells(reused, SlabXNode, opaque, settings, second, stats);
  RenderSlabCells(fresh, SlabXNode, opaque, settings, alone, stats);
  const int differ = PixelsDiffering(alone, second);
  BV_CHECK(differ == 0, "faces kept under another transfer function: %d pixels differ", differ);
  BV_CHECK(fresh.Shared.Hits > 0, "no face shared by its net");
}

// Early termination: in a nearly opaque slab, pixels stop taking segments once saturated
// (the cells behind are culled or their segments hidden), and stay below full opacity.
void TestEarlyTermination()
{
  bv::Frame frame;
  SetupTopCamera(frame, 64, true);
  bv::RenderStatistics stats;
  RenderSlab(bv::OpacityMode::Physical, frame, stats, 0.9, 0.02);
  int saturated = 0;
  float hi = 0.f;
  for (const bv::Pixel& p : frame.Color)
  {
    saturated += p.Saturated();
    hi = std::max(hi, p.A);
  }
  BV_CHECK(saturated > 1000, "only %d saturated pixels", saturated);
  BV_CHECK(stats.Culled + stats.Hidden > 0, "nothing skipped behind saturated pixels");
  BV_CHECK(hi <= 1.f, "opacity above 1: %.6f", hi);
}

// Deferred mode (the cells of a visibility cycle), on the slab with its height as data and a
// colour ramp over it: the fragments sorted per pixel come in the order direct compositing of
// the cells front to back uses, so the image is the same bit for bit, with the cells given back
// to front, and with them front to back while the fragment store overflows and composites in
// batches. Direct compositing back to front is not (the check can fail). One step per pixel
// (no AdaptiveSteps): the slab's inner faces across x and y are vertical curtains, edge-on in
// this parallel view, and a face whose edges are stitched to a coarser or finer lattice
// (RenderFace's zipped strips) has triangles across its curtain's curve there, which a ray
// crosses twice; the two cells' segments then interleave along it, so that the order of the
// cells in a layer is no longer the order along those rays (the intervals stay disjoint).
void TestDeferred()
{
  auto node = [](int i, int j, int k, int ch)
  { return ch < 3 ? bvtest::SlabNode(i, j, k, ch) : bvtest::SlabNode(i, j, k, 2) / L; };
  const bv::TransferFunctionTable tf = Ramp(0.2f, 0.8f);
  bv::RenderSettings settings;
  settings.UnitDistance = UnitDistance;
  settings.AdaptiveSteps = false;
  // defer: < 0 directly, 0 deferred, > 0 deferred keeping at most that many fragments.
  auto render = [&](bv::Frame& frame, bv::RenderStatistics& stats, int defer, bool backToFront)
  {
    SetupTopCamera(frame, 48, true); // parallel: the layer order is the visibility order
    bv::CellRenderer renderer;
    if (defer >= 0)
      renderer.BeginDeferred();
    if (defer > 0)
      renderer.MaxFragments = size_t(defer);
    RenderSlabCells(renderer, node, tf, settings, frame, stats, backToFront);
    if (defer >= 0)
      renderer.FlushDeferred(frame);
  };
  bv::Frame direct, deferred, batches, wrong;
  bv::RenderStatistics s0, s1, s2, s3;
  render(direct, s0, -1, false);
  render(deferred, s1, 0, true);
  render(batches, s2, 500, false);
  render(wrong, s3, -1, true);
  const double wrongPsnr = bvtest::FramePsnr(direct, wrong, [](double) {});
  BV_CHECK(wrongPsnr < 40.0, "back to front composited directly: %.1f dB", wrongPsnr);
  int differ[2] = { 0, 0 };
  for (size_t i = 0; i < direct.Color.size(); ++i)
  {
    const bv::Pixel& a = direct.Color[i];
    int k = 0;
    for (const bv::Frame* f : { &deferred, &batches })
    {
      const bv::Pixel& b = f->Color[i];
      differ[k++] += a.R != b.R || a.G != b.G || a.B != b.B || a.A != b.A ||
        direct.FrontDepth[i] != f->FrontDepth[i];
    }
  }
  BV_CHECK(differ[0] == 0 && differ[1] == 0,
    "deferred images differ from direct compositing at %d / %d pixels", differ[0], differ[1]);
  BV_CHECK(s1.Overflows == 0 && s2.Overflows > 10 && s2.Composited == s0.Composited,
    "overflows %lld / %lld, composited %lld vs %lld", s1.Overflows, s2.Overflows, s2.Composited,
    s0.Composited);
}

// A frame set up again keeps its rays' factors only for the same image size and projection
// (but for its depth row: a new near plane keeps them): after any sequence of set-ups, each
// frame's factors, largest factor and clearing are those of a fresh frame of the same set-up,
// bit for bit (its image, opaque and front depths cleared too).
void TestFrameReuse()
{
  const glm::dmat4 v1 = glm::lookAt(glm::dvec3(2, 1, 3), glm::dvec3(0), glm::dvec3(0, 0, 1));
  const glm::dmat4 v2 = glm::rotate(v1, 0.1, glm::dvec3(0, 0, 1));
  const glm::dmat4 p1 = glm::perspective(glm::radians(40.0), 1.0, 0.5, 10.0);
  const glm::dmat4 p2 = glm::perspective(glm::radians(25.0), 1.3, 0.5, 10.0);
  const glm::dmat4 p3 = glm::perspective(glm::radians(40.0), 1.0, 0.6, 10.0); // near only
  const glm::dmat4 o = glm::ortho(-1.0, 1.0, -1.0, 1.0, 0.5, 10.0);
  // Projections that differ from the one before in one of the rows x, y, w alone: the aspect
  // (row x), the frustum's bottom and top (row y), and a frustum whose rows x and y are the
  // orthographic o's (row w).
  const glm::dmat4 ax = glm::perspective(glm::radians(40.0), 1.3, 0.5, 10.0);
  const glm::dmat4 f1 = glm::frustum(-0.5, 0.5, -0.5, 0.5, 0.5, 10.0);
  const glm::dmat4 fy = glm::frustum(-0.5, 0.5, -0.3, 0.6, 0.5, 10.0);
  struct Step
  {
    int W, H;
    const glm::dmat4* V;
    const glm::dmat4* P;
  };
  const Step steps[] = { { 16, 12, &v1, &p1 }, { 16, 12, &v2, &p1 }, { 16, 12, &v2, &p2 },
    { 12, 16, &v2, &p2 }, { 16, 12, &v1, &p3 }, { 16, 12, &v1, &o }, { 16, 12, &v1, &p1 },
    { 8, 24, &v1, &p1 }, { 8, 16, &v1, &p1 }, { 8, 24, &v1, &p1 }, // fewer pixels, more again
    { 8, 24, &v1, &ax }, { 8, 24, &v1, &f1 }, { 8, 24, &v1, &fy }, { 8, 24, &v1, &f1 },
    { 8, 24, &v1, &o }, { 8, 24, &v1, &p1 } };
  bv::Frame reused;
  int n = 0;
  for (const Step& st : steps)
  {
    reused.Setup(st.W, st.H, *st.V, *st.P);
    bv::Frame fresh;
    fresh.Setup(st.W, st.H, *st.V, *st.P);
    bool same = reused.RayFactor.size() == fresh.RayFactor.size() &&
      reused.MaxRayFactor == fresh.MaxRayFactor && reused.Width == fresh.Width &&
      reused.Height == fresh.Height && reused.Color.size() == fresh.Color.size();
    for (size_t i = 0; same && i < fresh.RayFactor.size(); ++i)
      same = reused.RayFactor[i] == fresh.RayFactor[i] &&
        reused.OpaqueDepth[i] == fresh.OpaqueDepth[i] &&
        reused.FrontDepth[i] == fresh.FrontDepth[i] && reused.Color[i].A == 0.f;
    BV_CHECK(same, "set-up %d (%d x %d): the reused frame differs from a fresh one", n, st.W, st.H);
    // Dirty the image for the next set-up to clear.
    for (size_t i = 0; i < reused.Color.size(); ++i)
    {
      reused.Color[i].A = 0.5f;
      reused.OpaqueDepth[i] = reused.FrontDepth[i] = 1.f;
    }
    ++n;
  }
  BV_CHECK(steps[1].P == steps[0].P && reused.MaxRayFactor > 1.0, "the test's views");
}

// The screen box of a cell's world box (BoxBounds, what the mapper keeps across frames)
// holds the box of its control points (CellBounds) and its depth is no larger, for warped
// cells under oblique perspective and parallel views, also reaching behind the near plane.
void TestBoxBounds()
{
  int checked = 0, full = 0;
  for (int view = 0; view < 3; ++view)
  {
    bv::Frame frame;
    const glm::dvec3 eye =
      view == 2 ? glm::dvec3(0.5, 0.5, 0.55) : glm::dvec3(-1.5, -1.0, 2.5); // 2: inside
    // (The inside view looks down z: its up vector must not be z, a NaN matrix.)
    const glm::dmat4 v = glm::lookAt(
      eye, glm::dvec3(0.5, 0.5, 0.2), view == 2 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1));
    const glm::dmat4 p = view == 1 ? glm::ortho(-1.5, 1.5, -1.5, 1.5, 0.5, 8.0)
                                   : glm::perspective(glm::radians(40.0), 1.0, 0.1, 8.0);
    frame.Setup(97, 97, v, p);
    std::vector<double> ctrl(256), scratch;
    auto node = [](int i, int j, int k, int ch) { return Node(i, j, k, ch); };
    auto ok = [](int, int, int) { return true; };
    const int dims[3] = { N, N, N };
    for (int k = 0; k + 1 < N; ++k)
      for (int j = 0; j + 1 < N; ++j)
        for (int i = 0; i + 1 < N; ++i)
        {
          bv::GridCellControlPoints(dims, i, j, k, 4, 1.0, nullptr, node, ok, ctrl.data(), scratch);
          double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
          for (int c = 0; c < 64; ++c)
            for (int a = 0; a < 3; ++a)
            {
              lo[a] = std::min(lo[a], ctrl[4 * c + a]);
              hi[a] = std::max(hi[a], ctrl[4 * c + a]);
            }
          bv::PixelRect tight, loose;
          double tightDepth = 0.0, looseDepth = 0.0;
          BV_CHECK(
            bv::CellRenderer::CellBounds(ctrl.data(), frame, frame.Bounds(), tight, tightDepth),
            "cell %d %d %d: control points not finite", i, j, k);
          bv::CellRenderer::BoxBounds(lo, hi, frame, frame.Bounds(), loose, looseDepth);
          BV_CHECK(looseDepth <= tightDepth, "view %d cell %d %d %d: depth %g > %g", view, i, j, k,
            looseDepth, tightDepth);
          if (!tight.Empty())
          {
            BV_CHECK(loose.X0 <= tight.X0 && loose.Y0 <= tight.Y0 && loose.X1 >= tight.X1 &&
                loose.Y1 >= tight.Y1,
              "view %d cell %d %d %d: box [%d %d %d %d] misses [%d %d %d %d]", view, i, j, k,
              loose.X0, loose.Y0, loose.X1, loose.Y1, tight.X0, tight.Y0, tight.X1, tight.Y1);
            ++checked;
          }
          if (loose.X0 == 0 && loose.Y0 == 0 && loose.X1 == 97 && loose.Y1 == 97)
            ++full;
        }
  }
  BV_CHECK(checked > 100 && full > 0, "%d boxes checked, %d of the whole image", checked, full);
}

// The store of shared faces on its own: faces found while kept and intact, with their own
// fragments; not found once released, after their place in the ring of faces was taken, or
// after their fragments were overwritten; hash collisions (the index probes linearly and
// closes the gaps of released faces) change nothing, whether the colliding hashes are equal
// (scheme 0: the index's tags equal, the keys told apart by their entries) or only their home
// slots (scheme 1: the tags tell them apart).
void TestSharedFacesStore(int scheme)
{
  bv::Frame frame;
  frame.Setup(8, 8, glm::dmat4(1.0), glm::dmat4(1.0));
  auto key = [&frame, scheme](int face)
  {
    double net[16][5];
    for (int i = 0; i < 16; ++i)
      for (int ch = 0; ch < 5; ++ch)
        net[i][ch] = face + 0.01 * i + 0.1 * ch;
    bv::SharedFaces::Key k;
    k.Set(net, true, 256, 1.0, 0.f, 1.0, frame.Bounds(), frame);
    k.Hash = static_cast<uint64_t>(face % 5); // clusters of colliding hashes
    if (scheme == 1)
      k.Hash += static_cast<uint64_t>(face + 1) << 12; // the same home slots, other tags
    return k;
  };
  auto keep = [&](bv::SharedFaces& store, int face, int fragments)
  {
    std::vector<bv::SharedFaces::Fragment>& f = store.Begin();
    for (int i = 0; i < fragments; ++i)
      f.push_back(bv::SharedFaces::Fragment{ face, i, 0.f, 0.f });
    store.Keep(key(face));
  };
  auto intact = [&](const bv::SharedFaces& store, int face, int fragments)
  {
    const long e = store.Find(key(face));
    if (e < 0 || store.Count(e) != static_cast<size_t>(fragments))
      return false;
    const bv::SharedFaces::Fragment* f = store.Fragments(e);
    for (int i = 0; i < fragments; ++i)
      if (f[i].X != face || f[i].Y != i)
        return false;
    return true;
  };
  bv::SharedFaces store;
  store.MaxFaces = 64;
  store.MaxFragments = 1000;
  for (int face = 0; face < 40; ++face)
    keep(store, face, face % 4);
  for (int face = 0; face < 40; face += 2)
    store.Release(store.Find(key(face)));
  int wrong = 0;
  for (int face = 0; face < 40; ++face)
    wrong += (face % 2 == 1) != intact(store, face, face % 4);
  BV_CHECK(wrong == 0, "store %d: %d of 40 faces wrong after releasing every other", scheme, wrong);
  // 64 faces more: the 20 left give their places in the ring of 64 faces.
  for (int face = 100; face < 164; ++face)
    keep(store, face, 1);
  wrong = 0;
  for (int face = 1; face < 40; face += 2)
    wrong += store.Find(key(face)) >= 0;
  for (int face = 100; face < 164; ++face)
    wrong += !intact(store, face, 1);
  BV_CHECK(wrong == 0, "store %d: %d faces wrong after the ring of faces wrapped", scheme, wrong);
  // A face of 990 fragments overwrites the older ones' fragments.
  keep(store, 200, 990);
  wrong = !intact(store, 200, 990);
  for (int face = 100; face < 150; ++face)
    wrong += store.Find(key(face)) >= 0;
  BV_CHECK(wrong == 0, "store %d: %d faces wrong after the fragments wrapped", scheme, wrong);
  // Too many fragments for the store: not kept.
  keep(store, 300, 1001);
  BV_CHECK(store.Find(key(300)) < 0, "store %d: a face larger than the store was kept", scheme);
}

// A store keeps the keys' common part (frame serial, context) once for its faces: a face id
// kept under one context is not found under another (rectangle, near-plane state, frame), both
// are kept side by side, and more contexts than the store holds forget the older faces only.
void TestSharedFacesCommons()
{
  bv::Frame frame;
  frame.Setup(64, 64, glm::dmat4(1.0), glm::dmat4(1.0));
  auto key = [&](int64_t id, int rect, bool inFront)
  {
    bv::SharedFaceIds::Key k;
    k.Set(id, inFront, 256, 1.0, 0.f, 1.0, bv::PixelRect{ 0, rect, 64, 64 }, frame);
    return k;
  };
  bv::SharedFaceIds store;
  auto keep = [&](const bv::SharedFaceIds::Key& k, int fragments)
  {
    std::vector<bv::SharedFaceIds::Fragment>& f = store.Begin();
    for (int i = 0; i < fragments; ++i)
      f.push_back(bv::SharedFaceIds::Fragment{ static_cast<int>(k.F), i, 0.f, 0.f });
    store.Keep(k);
  };
  auto count = [&](const bv::SharedFaceIds::Key& k)
  {
    const long e = store.Find(k);
    return e < 0 ? -1 : static_cast<int>(store.Count(e));
  };
  keep(key(5, 0, true), 2);
  int wrong = count(key(5, 0, true)) != 2;
  wrong += count(key(5, 1, true)) != -1;  // another rectangle
  wrong += count(key(5, 0, false)) != -1; // behind the near plane
  keep(key(5, 1, true), 3);
  keep(key(6, 0, false), 4);
  wrong += count(key(5, 0, true)) != 2 || count(key(5, 1, true)) != 3 ||
    count(key(6, 0, false)) != 4 || count(key(6, 0, true)) != -1;
  BV_CHECK(wrong == 0, "%d faces wrong under two contexts", wrong);
  const bv::SharedFaceIds::Key old = key(5, 0, true);
  frame.Setup(64, 64, glm::dmat4(1.0), glm::dmat4(1.0)); // a new frame: another serial
  BV_CHECK(count(key(5, 0, true)) == -1, "a face found in the frame after its own");
  BV_CHECK(count(old) == 2, "a face lost when a key of another frame was looked up");
  // 100 contexts: the faces kept under the last ones are found, none wrongly.
  for (int r = 0; r < 100; ++r)
    keep(key(1000 + r, 2 + r, r % 2 == 0), 1 + r % 3);
  int found = 0;
  wrong = 0;
  for (int r = 0; r < 100; ++r)
  {
    const int n = count(key(1000 + r, 2 + r, r % 2 == 0));
    found += n > 0;
    wrong += n > 0 && n != 1 + r % 3;
    wrong += count(key(1000 + r, 300 + r, r % 2 == 0)) != -1;
  }
  BV_CHECK(wrong == 0 && found > 0 && count(key(1099, 101, false)) == 1 && found < 100,
    "%d faces wrong, %d found after 100 contexts", wrong, found);
}

// TransferFunctionTable::Transparent: where true, every lookup in the interval composites
// nothing; it is true wherever the interval keeps one entry clear of the visible ones.
void TestTransparent()
{
  for (const double offset : { 0.0, -3.0, 1e5 })
  {
    // Opacity 0 on [offset, offset + 0.4], then a ramp; 0 again above offset + 0.9.
    const double lo = offset, hi = offset + 1.0;
    bv::TransferFunctionTable tf;
    tf.Build(101, lo, hi,
      [&](double s, float c[4])
      {
        const double u = s - offset;
        c[0] = c[1] = c[2] = 1.f;
        c[3] = u <= 0.4 + 1e-9 || u >= 0.9 - 1e-9 ? 0.f : float(u - 0.4);
      });
    int transparent = 0, wrong = 0;
    for (int i = 0; i < 2000; ++i)
    {
      // Intervals over and beyond the range, some of them points.
      const double a = lo - 0.2 + 1.4 * ((i * 7919) % 2000) / 2000.0;
      const double b = i % 5 == 0 ? a : a + 0.3 * ((i * 104729) % 1000) / 1000.0;
      if (!tf.Transparent(a, b))
        continue;
      ++transparent;
      for (int k = 0; k <= 64; ++k)
      {
        const double s = a + (b - a) * k / 64.0;
        float d[5], f[5];
        tf.Lookup(s, d);
        tf.Lookup(static_cast<float>(s), f);
        wrong += d[3] != 0.f || d[4] != 0.f || f[3] != 0.f || f[4] != 0.f;
      }
    }
    BV_CHECK(wrong == 0, "transparent (offset %g): %d lookups not transparent", offset, wrong);
    BV_CHECK(transparent > 200, "transparent (offset %g): only %d intervals", offset, transparent);
    if (offset > 1.0)
      continue; // float's rounding there is most of an entry: the margin grows with it
    // One entry (0.01) clear of the visible entries, and beyond the range (clamped to the ends).
    BV_CHECK(tf.Transparent(lo + 0.05, lo + 0.37) && tf.Transparent(lo - 5.0, lo + 0.2) &&
        tf.Transparent(lo + 0.93, hi + 7.0) && tf.Transparent(lo + 0.2, lo + 0.2),
      "transparent (offset %g): a clear interval is not", offset);
    BV_CHECK(!tf.Transparent(lo + 0.3, lo + 0.5) && !tf.Transparent(lo - 1.0, hi + 1.0) &&
        !tf.Transparent(lo + 0.6, lo + 0.6) && !tf.Transparent(lo + 0.5, lo + 0.2),
      "transparent (offset %g): a visible (or reversed) interval is called transparent", offset);
    const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
    BV_CHECK(!tf.Transparent(nan, hi) && !tf.Transparent(lo, nan) && !tf.Transparent(-inf, inf),
      "transparent (offset %g): NaN or the whole line called transparent", offset);
    BV_CHECK(tf.Transparent(-inf, lo + 0.1) && tf.Transparent(lo + 0.95, inf),
      "transparent (offset %g): an infinite bound beyond a transparent end is not", offset);
  }
  bv::TransferFunctionTable none;
  BV_CHECK(!none.Transparent(0.0, 1.0), "transparent: an empty table");
}

// The largest extinction over a data interval (the faces' depth term): at least every lookup's
// (double and float) in the interval, at most the largest entry within two entries of it and at
// least the largest entry inside it, for tables of every size (the query's levels of maxima),
// also far from the origin (float's rounding there spans entries); the whole table's for NaN
// or reversed bounds, 0 for an empty table.
// Nonlinearity bounds how far the looked-up r, g, b and extinction (relative to the table's
// largest) depart from their chord between any two values of an interval, for tables with
// kinks, a narrow opacity peak and smooth curves; it is 0 up to rounding on a linear table, at
// most twice the true departure across a single kink, and large over a narrow peak.
void TestNonlinearity()
{
  const int n = 257; // entries at multiples of 1/256: the kink at 0.5 is one
  auto build = [n](auto&& rgba)
  {
    bv::TransferFunctionTable tf;
    tf.Build(n, 0.0, 1.0, rgba);
    return tf;
  };
  const bv::TransferFunctionTable linear = build([](double s, float c[4])
    { c[0] = float(s), c[1] = float(1.0 - s), c[2] = 0.25f, c[3] = 0.3f; });
  const bv::TransferFunctionTable kink = build([](double s, float c[4])
    { c[0] = float(2.0 * std::fabs(s - 0.5)), c[1] = c[2] = 0.5f, c[3] = 0.3f; });
  const bv::TransferFunctionTable peak = build([](double s, float c[4])
    { c[0] = c[1] = c[2] = 1.f, c[3] = std::fabs(s - 0.52) < 0.004 ? 0.5f : 0.f; });
  const bv::TransferFunctionTable smooth = build(
    [](double s, float c[4])
    {
      c[0] = float(0.5 + 0.5 * std::sin(9.0 * s)), c[1] = float(s * s), c[2] = 0.2f;
      c[3] = float(0.05 + 0.9 * s * s * s);
    });
  const double a0 = linear.Nonlinearity(0.0, 1.0);
  BV_CHECK(a0 < 1e-5, "linear table: nonlinearity %g", a0);
  const double k0 = kink.Nonlinearity(0.4, 0.6), k1 = kink.Nonlinearity(0.1, 0.3);
  BV_CHECK(k0 >= 0.2 && k0 <= 0.45 && k1 < 1e-5,
    "kink: %g over [0.4, 0.6] (departs 0.2), %g beside", k0, k1);
  const double p0 = peak.Nonlinearity(0.5, 0.53);
  BV_CHECK(p0 > 1.0, "narrow peak: nonlinearity %g", p0);
  int checked = 0, exceeded = 0;
  for (const bv::TransferFunctionTable* tf : { &linear, &kink, &peak, &smooth })
    for (int q = 0; q < 400; ++q)
    {
      const double a = ((q * 7919) % 1000) / 1000.0,
                   b = std::min(a + ((q * 104729) % 300) / 1000.0, 1.0);
      const double bound = tf->Nonlinearity(a, b);
      float ca[5], cb[5];
      tf->Lookup(a, ca);
      tf->Lookup(b, cb);
      for (int j = 1; j < 40; ++j)
      {
        const double f = j / 40.0;
        float c[5];
        tf->Lookup(a + f * (b - a), c);
        for (int k = 0; k < 5; ++k)
        {
          if (k == 3)
            continue;
          const double scale = k == 4 ? 1.0 / std::max(tf->GetMaxExtinction(), 1e-30) : 1.0;
          const double chord = (1.0 - f) * ca[k] + f * cb[k];
          ++checked;
          exceeded += std::fabs(c[k] - chord) * scale > bound + 1e-6;
        }
      }
    }
  BV_CHECK(checked > 50000 && exceeded == 0, "nonlinearity: %d of %d lookups beyond the bound",
    exceeded, checked);
}

void TestMaxExtinction()
{
  for (const double offset : { 0.0, 1e6 })
    for (const int n : { 2, 3, 7, 64, 65, 101, 1000, 1024, 1025 })
    {
      const double lo = offset - 1.0, span = 3.0;
      auto opacity = [offset](double s)
      {
        const double x = s - offset;
        const double a = 0.5 + 0.45 * std::sin(7.3 * x + 0.4) * std::cos(2.1 * x * x);
        return a < 0.2 ? 0.f : float(a);
      };
      bv::TransferFunctionTable tf;
      tf.Build(n, lo, lo + span,
        [&](double s, float c[4])
        {
          c[0] = c[1] = c[2] = 1.f;
          c[3] = opacity(s);
        });
      // The entries' extinctions, as the table computes them from its opacities.
      std::vector<double> entry(n);
      double all = 0.0;
      for (int i = 0; i < n; ++i)
      {
        const double a =
          std::min(static_cast<double>(opacity(lo + span * i / (n - 1))), 1.0 - 1e-7);
        entry[i] = -static_cast<double>(static_cast<float>(std::log1p(-a)));
        all = std::max(all, entry[i]);
      }
      auto largest = [&](double i0, double i1)
      {
        double m = 0.0;
        for (int i = std::max(static_cast<int>(std::ceil(i0)), 0);
             i <= std::min(static_cast<int>(std::floor(i1)), n - 1); ++i)
          m = std::max(m, entry[i]);
        return m;
      };
      int low = 0, loose = 0;
      for (int q = 0; q < 3000; ++q)
      {
        const double a = lo - 0.5 + 4.0 * ((q * 7919) % 3000) / 3000.0;
        const double b = q % 7 == 0 ? a : a + 1.5 * ((q * 104729) % 1000) / 1000.0;
        const double k = tf.MaxExtinction(a, b);
        for (int j = 0; j <= 50; ++j)
        {
          const double v = a + (b - a) * j / 50.0;
          float d[5], f[5];
          tf.Lookup(v, d);
          tf.Lookup(static_cast<float>(v), f);
          low += -d[4] > k * (1 + 1e-6) || -f[4] > k * (1 + 1e-6);
        }
        if (offset == 0.0)
        {
          // In entries: within two entries of the interval, and no less than inside it.
          const double x0 = (a - lo) * (n - 1) / span, x1 = (b - lo) * (n - 1) / span;
          const double last = n - 1;
          const double c0 = std::min(std::max(x0, 0.0), last),
                       c1 = std::min(std::max(x1, 0.0), last);
          loose += k > largest(std::floor(c0) - 2, std::ceil(c1) + 2) || k < largest(c0, c1);
        }
      }
      BV_CHECK(low == 0, "max extinction (%d entries at %g): %d lookups above it", n, offset, low);
      BV_CHECK(loose == 0, "max extinction (%d entries): %d intervals off the entries around them",
        n, loose);
      const double inf = std::numeric_limits<double>::infinity();
      BV_CHECK(tf.GetMaxExtinction() == all && tf.MaxExtinction(std::nan(""), lo) == all &&
          tf.MaxExtinction(lo + 2.0, lo + 1.0) == all && tf.MaxExtinction(-inf, inf) == all,
        "max extinction (%d entries at %g): the whole table's %g, expected %g", n, offset,
        tf.GetMaxExtinction(), all);
    }
  bv::TransferFunctionTable none;
  BV_CHECK(none.MaxExtinction(0.0, 1.0) == 0.0 && none.GetMaxExtinction() == 0.0,
    "max extinction of an empty table");
}

// A gently warped slab with data linear in its node indices (a fiftieth of the slab's warp).
double GentleNode(int i, int j, int k, int ch)
{
  if (ch == 3)
    return 0.3 + 0.1 * i + 0.05 * j;
  const double flat = double(ch < 2 ? (ch == 0 ? i : j) : k) / (N - 1) * (ch == 2 ? L : 1.0);
  return flat + (bvtest::SlabNode(i, j, k, ch) - flat) / 50.0;
}

// The slab (a data ramp across it) and a gently warped one (GentleNode) in images of 8 to 96
// pixels: their cells a pixel or two across up to a dozen, so that some, all or none have
// faces of one quad. The quad test (CellRenderer::FindQuadFaces) on and off give the same image
// bit for bit.
void TestQuadFaces()
{
  const bv::TransferFunctionTable tf = Ramp(0.3f, 0.4f);
  long long found[2] = { 0, 0 }, gentleModes[5] = { 0, 0, 0, 0, 0 }, cells = 0;
  for (int gentle = 0; gentle < 2; ++gentle)
    for (int size : { 8, 16, 32, 96 })
      for (int mode = 0; mode < 5; ++mode)
        for (int share = 0; share < 3; ++share)
        {
          // 0: Physical; 1: Physical with a unit distance that makes the faces' depth term bind;
          // 2: PerLayer; 3: None; 4: one step per pixel (no flatness).
          bv::RenderSettings settings;
          settings.Opacity = mode == 2
            ? bv::OpacityMode::PerLayer
            : (mode == 3 ? bv::OpacityMode::None : bv::OpacityMode::Physical);
          settings.UnitDistance = mode == 1 ? 1e-4 : UnitDistance;
          settings.AdaptiveSteps = mode != 4;
          settings.ShareFaces = share != 0;
          bv::Frame frames[2];
          long long quads[2] = { 0, 0 };
          for (int test = 0; test < 2; ++test)
          {
            SetupTopCamera(frames[test], size, size == 16);
            bv::CellRenderer renderer;
            renderer.FindQuadFaces = test == 1;
            bv::RenderStatistics stats;
            if (gentle)
              RenderSlabCells(
                renderer, GentleNode, tf, settings, frames[test], stats, false, share == 2);
            else
              RenderSlabCells(
                renderer, SlabXNode, tf, settings, frames[test], stats, false, share == 2);
            quads[test] = renderer.QuadCells;
            if (test == 1)
              cells += stats.Cells;
          }
          const int differ = PixelsDiffering(frames[0], frames[1]);
          BV_CHECK(differ == 0 && quads[0] == 0,
            "quad faces (%s slab, %d pixels, mode %d, sharing %d): %d pixels differ",
            gentle ? "gentle" : "warped", size, mode, share, differ);
          BV_CHECK(mode == 4 ? quads[1] == 0 : true, "quad faces without flatness: %lld", quads[1]);
          found[gentle] += quads[1];
          if (gentle)
            gentleModes[mode] += quads[1];
        }
  // The gentle slab's cells have faces of one quad in the smaller images in every mode with
  // flatness, fewer where the faces' depth term holds some back (Physical: a fraction of those
  // of None), fewer still where it binds harder (mode 1: none here); not all of them.
  BV_CHECK(gentleModes[2] > 0 && gentleModes[3] > 0 && gentleModes[0] > 0 &&
      gentleModes[0] < gentleModes[3] && gentleModes[1] < gentleModes[0] &&
      found[0] + found[1] < cells,
    "cells of quad faces: %lld + %lld of %lld (gentle slab by mode: %lld %lld %lld %lld)", found[0],
    found[1], cells, gentleModes[0], gentleModes[1], gentleModes[2], gentleModes[3]);
  std::printf("quad faces: %lld (warped slab) + %lld (gentle slab: %lld / %lld / %lld / %lld by "
              "mode) of %lld cells\n",
    found[0], found[1], gentleModes[0], gentleModes[1], gentleModes[2], gentleModes[3], cells);
}

// A box cell seen from above (parallel), its data constant along z and bicubic across: the
// faces are flat, and their data are the patch's at each fragment (the ray's entry and exit
// have the same data, so a pixel's colour over its opacity is the data at its centre, the
// ramp's red). Strongly curved data (a lattice by the data alone would take many steps; errors
// of 0.1 interpolated over a quad) and barely curved ones (within the sheets' tolerance but not
// within the faces': 7e-4 interpolated at the centre), in the 8 orientations of the cell's
// (a, b) net, with the cell's faces found one quad at once (QuadFaces) and by their own
// analysis, with its control points evenly spaced (each face one quad) and unevenly along x (a
// lattice of many steps, untiled and tiled; its edges take the same steps, so it is the lattice
// alone, not stitched to them by ZipEdge): every pixel within 1e-5
// of the closed form, plus the data's change over 0.06 pixel where the lattice is uneven (the
// chords' tolerance, 0.05 pixel). In None mode, and in PerLayer, where the top and bottom faces' w
// (taken at the fragments from the face's corners) gives the layer opacity exactly.
void TestFaceData()
{
  const double x0 = 0.1, side = 0.8, H = 0.5, Opacity = 0.3;
  const int size = 96;
  struct Case
  {
    const char* Name;
    double Data[16]; // at (A, B) = A + 4 B of the box's lattice
  };
  const double e = 0.0012;
  const Case cases[] = {
    { "strongly curved",
      { 0.1, 0.9, 0.1, 0.9, 0.9, 0.1, 0.9, 0.5, 0.2, 0.8, 0.1, 0.9, 0.9, 0.3, 0.6, 0.1 } },
    { "barely curved",
      { 0.5, 0.5, 0.5, 0.5, 0.5, 0.5 + e, 0.5 + e, 0.5, 0.5, 0.5 + e, 0.5 + e, 0.5, 0.5, 0.5, 0.5,
        0.5 } },
  };
  // The x of the lattice's columns: even, uneven (a lattice of a dozen steps) and very uneven
  // (more than a tile's, TileSteps: tiled).
  const double spacings[3][4] = { { 0.0, 1.0 / 3, 2.0 / 3, 1.0 }, { 0.0, 0.1, 0.5, 1.0 },
    { 0.0, 0.6, 0.4, 1.0 } };
  const char* spacingNames[3] = { "even", "uneven", "very uneven" };
  const double pixel = RayAt(true, size, 1, 0, 0.0).x - RayAt(true, size, 0, 0, 0.0).x;
  const bv::TransferFunctionTable tf = Ramp(0.5f, float(Opacity));
  for (const Case& c : cases)
    for (int spacing = 0; spacing < 3; ++spacing)
      for (int mode = 0; mode < 2; ++mode)
        for (int quads = 0; quads < 2; ++quads)
          for (int sym = 0; sym < 8; ++sym)
          {
            const double* g = spacings[spacing];
            // Control point (a, b, k) of the cell is the box's lattice point (A, B) of the
            // symmetry; k runs down where the symmetry reverses the orientation.
            const bool transpose = (sym & 4) != 0, flipA = (sym & 1) != 0, flipB = (sym & 2) != 0;
            const bool reversed = transpose != (flipA != flipB);
            std::vector<double> ctrl(64 * 4);
            for (int k = 0; k < 4; ++k)
              for (int b = 0; b < 4; ++b)
                for (int a = 0; a < 4; ++a)
                {
                  int A = transpose ? b : a, B = transpose ? a : b;
                  A = flipA ? 3 - A : A;
                  B = flipB ? 3 - B : B;
                  double* p = &ctrl[4 * (a + 4 * b + 16 * k)];
                  p[0] = x0 + side * g[A];
                  p[1] = x0 + side * B / 3.0;
                  p[2] = H * (reversed ? 3 - k : k) / 3.0;
                  p[3] = c.Data[A + 4 * B];
                }
            bv::Frame frame;
            SetupTopCamera(frame, size, true);
            bv::RenderSettings settings;
            settings.Opacity = mode ? bv::OpacityMode::PerLayer : bv::OpacityMode::None;
            bv::RenderStatistics stats;
            bv::CellRenderer renderer;
            renderer.FindQuadFaces = quads == 1;
            BV_CHECK(renderer.RenderCell(ctrl.data(), tf, settings, frame, frame.Bounds(), stats),
              "%s data, orientation %d: not rendered", c.Name, sym);
            int covered = 0, bad = 0;
            double worst = 0.0;
            ForSquarePixels(size, x0, side,
              [&](int x, int y, double X, double v)
              {
                // u of the pixel's x: the columns' cubic is increasing (bisection).
                auto column = [&](double t, double& slope)
                {
                  double bt[4], dt[4];
                  bv::CubicBasis(t, bt, dt);
                  slope = dt[0] * g[0] + dt[1] * g[1] + dt[2] * g[2] + dt[3] * g[3];
                  return bt[0] * g[0] + bt[1] * g[1] + bt[2] * g[2] + bt[3] * g[3];
                };
                double lo = 0.0, hi = 1.0, slope = 1.0;
                for (int it = 0; it < 60; ++it)
                {
                  const double mid = 0.5 * (lo + hi);
                  (column(mid, slope) < X ? lo : hi) = mid;
                }
                const double u = 0.5 * (lo + hi);
                column(u, slope);
                double bu[4], bvv[4], du[4], dv[4];
                bv::CubicBasis(u, bu, du);
                bv::CubicBasis(v, bvv, dv);
                double expect = 0.0, dsdu = 0.0;
                for (int B = 0; B < 4; ++B)
                  for (int A = 0; A < 4; ++A)
                  {
                    expect += bu[A] * bvv[B] * c.Data[A + 4 * B];
                    dsdu += du[A] * bvv[B] * c.Data[A + 4 * B];
                  }
                // The data's change over 0.06 pixel along x (u per pixel: 1 / (side x'(u))).
                const double tolerance =
                  1e-5 + (spacing ? 0.06 * pixel * std::fabs(dsdu) / (side * slope) : 0.0);
                const bv::Pixel& px = frame.Color[size_t(y) * size + x];
                double err = px.A > 0.f ? std::fabs(px.R / px.A - expect) / tolerance : 1e9;
                if (mode == 1)
                  err = std::max(err, std::fabs(px.A - Opacity) / 1e-5);
                ++covered;
                worst = std::max(worst, err);
                bad += err > 1.0 ? 1 : 0;
              });
            const char* how = mode ? "PerLayer" : "None";
            BV_CHECK(covered > 3000 && bad == 0,
              "%s data, %s spacing, %s, orientation %d: %d of %d pixels off the patch (worst "
              "%.2f of the tolerance)",
              c.Name, spacingNames[spacing], how, sym, bad, covered, worst);
            if (sym == 0)
              std::printf("face data (%s, %s spacing, %s, quad test %s): %d pixels, worst %.3f "
                          "of the tolerance\n",
                c.Name, spacingNames[spacing], how, quads ? "on" : "off", covered, worst);
            BV_CHECK(renderer.QuadCells == (quads && !spacing ? 1 : 0),
              "%s data, orientation %d: %lld cells of quad faces", c.Name, sym, renderer.QuadCells);
          }
}

int main()
{
  TestFrameReuse();
  TestFlatDataSheets();
  TestFaceData();
  TestQuadFaces();
  TestTransparent();
  TestMaxExtinction();
  TestNonlinearity();
  TestBoxBounds();
  TestSharedFacesStore(0);
  TestSharedFacesStore(1);
  TestSharedFacesCommons();
  TestSharedFaces();
  TestSharedFacesAcrossFrames();
  TestSharedFacesNewTable();
  TestSharedFacesOriented();
  TestDeferred();
  TestEarlyTermination();
  TestRasterizerWatertight();
  for (bool parallel : { true, false })
    for (bool cut : { false, true })
      TestPhysicalSlab(parallel, cut);
  // The same closed form with one step per pixel of the control polygons in the sheets too.
  for (bool cut : { false, true })
    TestPhysicalSlab(false, cut, Fovy, 256, false);
  for (int maxSteps : { 256, 16 })
    for (double fovy : { 0.05, 0.0005 })
      TestPhysicalSlab(false, false, fovy, maxSteps);
  TestSingleCell();
  TestBulgedFace();
  return BV_TEST_RESULT();
}
