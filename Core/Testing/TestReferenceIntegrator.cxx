// SPDX-License-Identifier: BSD-3-Clause
// The reference renderer on exact properties and closed forms:
// - Newton inversion of a curved tricubic cell recovers random parameters;
// - the ray intervals of an affine (rotated, scaled box) cell equal the analytic slab
//   intersection, for rays through the middle, rays grazing a corner (down to the grazing
//   resolution) and rays that miss;
// - on a curved cell every interval end lies on the cell's boundary and on the ray;
// - a slab of warped non-uniform cells whose data is the height z / L, with ln(1 - a(s)) = -k s,
//   composites in Physical mode to 1 - exp(-k l / (2 u)), l the ray's path length through the
//   slab: the cells' intervals telescope and the integration converges (parallel and
//   perspective);
// - PerLayer gives alpha = 1 - (1 - a)^(1/N) through one cell along its sheet axis;
// - halving the tolerance changes a curved, strongly varying image by < 0.1 of an 8-bit level;
// - opaque depth cuts the path;
// - the forward-difference renderer agrees with the reference on the slab at >= 40 dB, and at
//   >= 45 dB on the paper's torus of three quarter-turn cells, which rays leave and re-enter.
#include "bvCatmullRom.h"
#include "bvCellRenderer.h"
#include "bvReferenceIntegrator.h"
#include "bvSlabScene.h"
#include "bvTestUtilities.h"
#include "bvVisibility.h"

#include <glm/gtc/matrix_transform.hpp>

#include <vector>

namespace
{
using bvtest::EyeZ;
using bvtest::SetupTopCamera;
const double L = bvtest::SlabL, UnitDistance = 0.5, K = 2.0;
const int N = bvtest::SlabN;

// The shared slab whose data is its height: Catmull-Rom is linear in the node values, so
// data == z / L everywhere.
double Node(int i, int j, int k, int ch)
{
  return ch < 3 ? bvtest::SlabNode(i, j, k, ch) : bvtest::SlabNode(i, j, k, 2) / L;
}

std::vector<std::vector<double>> SlabCells()
{
  const int dims[3] = { N, N, N };
  std::vector<std::vector<double>> cells;
  std::vector<double> scratch;
  auto ok = [](int, int, int) { return true; };
  for (int ck = 0; ck < N - 1; ++ck)
    for (int cj = 0; cj < N - 1; ++cj)
      for (int ci = 0; ci < N - 1; ++ci)
      {
        cells.emplace_back(64 * 4);
        bv::GridCellControlPoints(
          dims, ci, cj, ck, 4, 1.0, nullptr, Node, ok, cells.back().data(), scratch);
      }
  return cells;
}

// ln(1 - a(s)) = -K s, white.
bv::TransferFunctionTable Exponential()
{
  bv::TransferFunctionTable tf;
  tf.Build(1024, 0.0, 1.0,
    [](double s, float c[4])
    {
      c[0] = c[1] = c[2] = 1.f;
      c[3] = static_cast<float>(-std::expm1(-K * s));
    });
  return tf;
}

void RenderReference(const std::vector<std::vector<double>>& ctrl,
  const bv::TransferFunctionTable& tf, const bv::ReferenceSettings& settings, bv::Frame& frame,
  bv::RenderStatistics& stats)
{
  std::vector<bv::ReferenceCell> cells;
  for (size_t c = 0; c < ctrl.size(); ++c)
    BV_CHECK(bv::SplitReferenceCell(ctrl[c].data(), frame, cells), "cell %d", int(c));
  std::vector<int64_t> all;
  for (size_t c = 0; c < cells.size(); ++c)
    all.push_back(static_cast<int64_t>(c));
  bv::ReferenceRenderer ref;
  for (int y = 0; y < frame.Height; y += 7) // in row tiles, as the mapper calls it
    ref.RenderRows(cells, all, tf, settings, frame, y, y + 7, stats);
}

// An affine cell: the unit cube scaled by (1, 0.6, 0.4), rotated and moved; data constant.
glm::dmat4 BoxMatrix()
{
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(0.1, -0.2, -3.0));
  m = glm::rotate(m, 0.7, glm::normalize(glm::dvec3(1.0, 2.0, 0.5)));
  return glm::scale(m, glm::dvec3(1.0, 0.6, 0.4));
}

std::vector<double> BoxCell(const glm::dmat4& m)
{
  double corners[8 * 4];
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec4 p = m * glm::dvec4(c & 1, (c >> 1) & 1, (c >> 2) & 1, 1.0);
    corners[4 * c] = p.x;
    corners[4 * c + 1] = p.y;
    corners[4 * c + 2] = p.z;
    corners[4 * c + 3] = 0.5;
  }
  std::vector<double> ctrl(64 * 4);
  bv::TrilinearToCubic(corners, 4, ctrl.data());
  return ctrl;
}

void TestInversion()
{
  // A curved cell: a unit cube with random control point perturbations.
  std::vector<double> ctrl(64 * 4);
  for (int i = 0; i < 64; ++i)
  {
    ctrl[4 * i] = (i % 4) / 3.0 + bvtest::Uniform(-0.05, 0.05);
    ctrl[4 * i + 1] = ((i / 4) % 4) / 3.0 + bvtest::Uniform(-0.05, 0.05);
    ctrl[4 * i + 2] = (i / 16) / 3.0 + bvtest::Uniform(-0.05, 0.05);
    ctrl[4 * i + 3] = bvtest::Uniform(0.0, 1.0);
  }
  double worst = 0.0;
  for (int n = 0; n < 50; ++n) // the factorised evaluation equals the direct one
  {
    const glm::dvec3 p(
      bvtest::Uniform(-0.5, 1.5), bvtest::Uniform(-0.5, 1.5), bvtest::Uniform(-0.5, 1.5));
    double o1[4], u1[4], v1[4], w1[4], o2[4], u2[4], v2[4], w2[4];
    bv::EvaluateSolidDerivatives(ctrl.data(), 4, p.x, p.y, p.z, o1, u1, v1, w1);
    bv::ReferenceRenderer::Evaluate(ctrl.data(), p, o2, u2, v2, w2);
    for (int ch = 0; ch < 4; ++ch)
      worst = std::max(worst,
        std::max(std::max(std::fabs(o1[ch] - o2[ch]), std::fabs(u1[ch] - u2[ch])),
          std::max(std::fabs(v1[ch] - v2[ch]), std::fabs(w1[ch] - w2[ch]))));
  }
  BV_CHECK(worst < 1e-13, "factorised evaluation differs by %g", worst);
  worst = 0.0;
  int failed = 0;
  for (int n = 0; n < 500; ++n)
  {
    const glm::dvec3 p(
      bvtest::Uniform(0.0, 1.0), bvtest::Uniform(0.0, 1.0), bvtest::Uniform(0.0, 1.0));
    double out[4];
    bv::EvaluateSolid(ctrl.data(), 4, p.x, p.y, p.z, out);
    glm::dvec3 q(0.5);
    double s = 0.0;
    if (!bv::ReferenceRenderer::Invert(
          ctrl.data(), glm::dvec3(out[0], out[1], out[2]), 1e-13, q, s))
    {
      ++failed;
      continue;
    }
    worst = std::max(worst, glm::length(q - p));
    worst = std::max(worst, std::fabs(s - out[3]));
  }
  BV_CHECK(failed == 0, "%d inversions failed", failed);
  BV_CHECK(worst < 1e-10, "inversion error %g", worst);
}

void TestBoxIntervals()
{
  const glm::dmat4 m = BoxMatrix(), inv = glm::inverse(m);
  const std::vector<double> ctrl = BoxCell(m);
  bv::Frame frame;
  frame.Setup(4, 4, glm::dmat4(1.0), glm::perspective(glm::radians(40.0), 1.0, 0.5, 10.0));
  bv::ReferenceCell cell;
  BV_CHECK(cell.Set(ctrl.data(), frame), "box cell");
  int hits = 0, misses = 0, grazing = 0;
  double worst = 0.0;
  for (int n = 0; n < 3000; ++n)
  {
    // Rays from near the origin towards random points around the box (some at its corners).
    bv::ReferenceRenderer::Ray ray;
    ray.O = glm::dvec3(bvtest::Uniform(-0.1, 0.1), bvtest::Uniform(-0.1, 0.1), 0.0);
    glm::dvec3 target;
    if (n % 3 == 0)
    {
      // Towards a point just inside or outside a random corner: grazing rays.
      const int c = n % 8;
      const glm::dvec3 corner(c & 1, (c >> 1) & 1, (c >> 2) & 1);
      const glm::dvec3 jitter(
        bvtest::Uniform(-0.04, 0.04), bvtest::Uniform(-0.04, 0.04), bvtest::Uniform(-0.04, 0.04));
      target = glm::dvec3(m * glm::dvec4(corner + jitter, 1.0));
    }
    else
    {
      target = glm::dvec3(m *
        glm::dvec4(
          bvtest::Uniform(-0.3, 1.3), bvtest::Uniform(-0.3, 1.3), bvtest::Uniform(-0.3, 1.3), 1.0));
    }
    ray.D = glm::normalize(target - ray.O);
    ray.TMax = 20.0;
    // Analytic: the ray in box coordinates against [0, 1]^3.
    const glm::dvec3 o(inv * glm::dvec4(ray.O, 1.0)), d(inv * glm::dvec4(ray.D, 0.0));
    double lo = 0.0, hi = ray.TMax;
    for (int k = 0; k < 3; ++k)
    {
      double a = (0.0 - o[k]) / d[k], b = (1.0 - o[k]) / d[k];
      if (a > b)
        std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    std::vector<bv::ReferenceRenderer::Interval> out;
    bv::ReferenceRenderer::RayIntervals(cell, 0, ray, 0.0, ray.TMax, out);
    if (hi > lo + 1e-3 * glm::length(cell.Hi - cell.Lo)) // GrazingResolution
    {
      ++hits;
      if (hi - lo < 0.05)
        ++grazing;
      BV_CHECK(out.size() == 1, "ray %d: %d intervals for [%g, %g]", n, int(out.size()), lo, hi);
      if (out.size() == 1)
        worst = std::max(worst, std::max(std::fabs(out[0].A.T - lo), std::fabs(out[0].B.T - hi)));
    }
    else if (hi < lo)
    {
      ++misses;
      BV_CHECK(out.empty(), "ray %d misses the box but has %d intervals", n, int(out.size()));
    }
  }
  BV_CHECK(worst < 1e-7, "interval ends off by %g", worst); // InsideTolerance, at grazing angles
  BV_CHECK(hits > 1000 && misses > 300 && grazing > 50, "hits %d misses %d grazing %d", hits,
    misses, grazing);
}

void TestCurvedIntervals()
{
  const std::vector<std::vector<double>> cells = SlabCells();
  bv::Frame frame;
  SetupTopCamera(frame, 16, false);
  const glm::dmat4 clipToView = glm::inverse(frame.ViewToClip);
  double worstBoundary = 0.0, worstRay = 0.0;
  int intervals = 0;
  for (size_t c = 0; c < cells.size(); c += 3)
  {
    bv::ReferenceCell cell;
    cell.Set(cells[c].data(), frame);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
      {
        const bv::ReferenceRenderer::Ray ray =
          bv::ReferenceRenderer::PixelRay(frame, clipToView, x, y);
        std::vector<bv::ReferenceRenderer::Interval> out;
        bv::ReferenceRenderer::RayIntervals(cell, 0, ray, 0.0, ray.TMax, out);
        for (const auto& iv : out)
          for (const auto* e : { &iv.A, &iv.B })
          {
            ++intervals;
            double pos[4];
            bv::EvaluateSolid(cell.Ctrl.data(), 4, e->P.x, e->P.y, e->P.z, pos);
            const glm::dvec3 x3 = ray.O + e->T * ray.D;
            worstRay = std::max(worstRay, glm::length(glm::dvec3(pos[0], pos[1], pos[2]) - x3));
            double edge = 1.0; // distance of the parameters to the nearest face
            for (int k = 0; k < 3; ++k)
              edge = std::min(edge, std::min(std::fabs(e->P[k]), std::fabs(e->P[k] - 1.0)));
            worstBoundary = std::max(worstBoundary, edge);
          }
      }
  }
  BV_CHECK(intervals > 100, "only %d interval ends", intervals);
  BV_CHECK(worstBoundary == 0.0, "interval end %g inside the cell", worstBoundary);
  BV_CHECK(worstRay < 1e-8, "interval end %g off the ray", worstRay);
}

void TestSlabClosedForm(bool parallel)
{
  const int size = 24;
  bv::Frame frame;
  SetupTopCamera(frame, size, parallel);
  bv::ReferenceSettings settings;
  settings.UnitDistance = UnitDistance;
  settings.ReferenceLength = 1.5;
  bv::RenderStatistics stats;
  RenderReference(SlabCells(), Exponential(), settings, frame, stats);
  const glm::dmat4 clipToView = glm::inverse(frame.ViewToClip);
  double worst = 0.0;
  int checked = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
    {
      // Only rays that enter through the top and leave through the bottom, away from the
      // slab's warped sides.
      const bv::ReferenceRenderer::Ray ray =
        bv::ReferenceRenderer::PixelRay(frame, clipToView, x, y);
      const glm::dmat4 toWorld = glm::inverse(frame.WorldToView);
      const glm::dvec3 o(toWorld * glm::dvec4(ray.O, 1.0)), d(toWorld * glm::dvec4(ray.D, 0.0));
      const double tTop = (L - o.z) / d.z, tBottom = (0.0 - o.z) / d.z;
      const glm::dvec3 top = o + tTop * d, bottom = o + tBottom * d;
      auto interior = [](const glm::dvec3& p)
      { return p.x > 0.1 && p.x < 0.9 && p.y > 0.1 && p.y < 0.9; };
      if (!interior(top) || !interior(bottom))
        continue;
      const double len = tBottom - tTop;
      const double expected = -std::expm1(-K * len / (2.0 * UnitDistance));
      const bv::Pixel& p = frame.Color[static_cast<size_t>(y) * size + x];
      worst = std::max(worst, std::max(std::fabs(p.A - expected), std::fabs(p.R - expected)));
      ++checked;
    }
  BV_CHECK(checked > 100, "only %d pixels checked", checked);
  BV_CHECK(worst < 2e-5, "%s slab: worst error %g against the closed form",
    parallel ? "parallel" : "perspective", worst);
  BV_CHECK(stats.Composited > 0 && stats.Samples > 0, "no statistics");
}

void TestPerLayer()
{
  // One cell (the unit cube, data constant) seen from the top in parallel projection.
  const std::vector<double> ctrl = BoxCell(glm::dmat4(1.0));
  bv::TransferFunctionTable tf;
  tf.Build(2, 0.0, 1.0,
    [](double, float c[4])
    {
      c[0] = c[1] = c[2] = 1.f;
      c[3] = 0.3f;
    });
  for (double thickness : { 1.0, 2.5 })
  {
    bv::Frame frame;
    frame.Setup(8, 8,
      glm::lookAt(glm::dvec3(0.5, 0.5, 3.0), glm::dvec3(0.5, 0.5, 0.0), glm::dvec3(0, 1, 0)),
      glm::ortho(-0.6, 0.6, -0.6, 0.6, 0.5, 5.0));
    bv::ReferenceSettings settings;
    settings.Opacity = bv::OpacityMode::PerLayer;
    settings.Thickness = thickness;
    bv::RenderStatistics stats;
    RenderReference({ ctrl }, tf, settings, frame, stats);
    const double expected = 1.0 - std::pow(1.0 - 0.3f, 1.0 / thickness);
    for (int y = 2; y < 6; ++y)
      for (int x = 2; x < 6; ++x)
        BV_CHECK_NEAR(frame.Color[y * 8 + x].A, expected, 1e-6, "PerLayer alpha");
  }
}

// A curved cell set with strongly varying data and a hue-like transfer function.
std::vector<std::vector<double>> WavyCells()
{
  std::vector<std::vector<double>> cells = SlabCells();
  for (auto& c : cells)
    for (int i = 0; i < 64; ++i)
      c[4 * i + 3] = 0.5 + 0.5 * std::sin(9.0 * c[4 * i] + 5.0 * c[4 * i + 1] * c[4 * i + 2]);
  return cells;
}

bv::TransferFunctionTable Hue()
{
  bv::TransferFunctionTable tf;
  tf.Build(256, 0.0, 1.0,
    [](double s, float c[4])
    {
      c[0] = static_cast<float>(0.5 + 0.5 * std::cos(6.0 * s));
      c[1] = static_cast<float>(0.5 + 0.5 * std::cos(6.0 * s + 2.0));
      c[2] = static_cast<float>(0.5 + 0.5 * std::cos(6.0 * s + 4.0));
      c[3] = static_cast<float>(0.6 * s * s);
    });
  return tf;
}

void TestConvergence()
{
  const std::vector<std::vector<double>> cells = WavyCells();
  const bv::TransferFunctionTable tf = Hue();
  bv::Frame a, b;
  SetupTopCamera(a, 20, false);
  SetupTopCamera(b, 20, false);
  bv::ReferenceSettings settings;
  settings.UnitDistance = 0.3;
  settings.ReferenceLength = 1.5;
  bv::RenderStatistics sa, sb;
  RenderReference(cells, tf, settings, a, sa);
  settings.Tolerance *= 0.5;
  RenderReference(cells, tf, settings, b, sb);
  double worst = 0.0, maxAlpha = 0.0;
  for (size_t i = 0; i < a.Color.size(); ++i)
  {
    worst = std::max(worst, double(std::fabs(a.Color[i].R - b.Color[i].R)));
    worst = std::max(worst, double(std::fabs(a.Color[i].G - b.Color[i].G)));
    worst = std::max(worst, double(std::fabs(a.Color[i].B - b.Color[i].B)));
    worst = std::max(worst, double(std::fabs(a.Color[i].A - b.Color[i].A)));
    maxAlpha = std::max(maxAlpha, double(a.Color[i].A));
  }
  BV_CHECK(maxAlpha > 0.2, "image too faint to test (%g)", maxAlpha);
  BV_CHECK(
    worst * 255.0 < 0.1, "halving the tolerance changed a pixel by %g 8-bit levels", worst * 255.0);
  BV_CHECK(sb.Composited > sa.Composited, "a finer tolerance took no more pieces (%lld vs %lld)",
    sb.Composited, sa.Composited);
}

void TestOpaqueCut()
{
  bv::Frame frame;
  SetupTopCamera(frame, 12, true);
  // Opaque geometry at world height z = L / 2, i.e. view depth EyeZ - L / 2.
  std::fill(frame.OpaqueDepth.begin(), frame.OpaqueDepth.end(), float(EyeZ - L / 2));
  bv::ReferenceSettings settings;
  settings.UnitDistance = UnitDistance;
  bv::RenderStatistics stats;
  RenderReference(SlabCells(), Exponential(), settings, frame, stats);
  // From z = L to L/2 the data runs from 1 to 1/2: tau = K / u * (L / 2) * 3 / 4.
  const double expected = -std::expm1(-K / UnitDistance * (L / 2) * 0.75);
  BV_CHECK_NEAR(frame.Color[6 * 12 + 6].A, expected, 2e-5, "alpha above opaque geometry");
}

void TestAgainstForwardDifferences()
{
  const std::vector<std::vector<double>> cells = WavyCells();
  const bv::TransferFunctionTable tf = Hue();
  const int size = 48;
  bv::Frame ref, fd;
  SetupTopCamera(ref, size, false);
  SetupTopCamera(fd, size, false);
  bv::ReferenceSettings settings;
  settings.UnitDistance = 0.3;
  settings.ReferenceLength = 1.5;
  bv::RenderStatistics stats;
  RenderReference(cells, tf, settings, ref, stats);
  bv::RenderSettings fdSettings;
  fdSettings.UnitDistance = 0.3;
  bv::CellRenderer renderer;
  for (int ck = N - 2; ck >= 0; --ck) // the eye is above: the top layer first
    for (int cj = 0; cj < N - 1; ++cj)
      for (int ci = 0; ci < N - 1; ++ci)
        renderer.RenderCell(
          cells[(ck * (N - 1) + cj) * (N - 1) + ci].data(), tf, fdSettings, fd, fd.Bounds(), stats);
  const double psnr = bvtest::FramePsnr(ref, fd, [](double) {});
  std::printf("forward differences against the reference: PSNR %.1f dB\n", psnr);
  BV_CHECK(psnr >= 40.0, "PSNR %.1f dB", psnr);
}
// The paper's three-quarter torus in three cells (a quarter turn each): rays near the inner
// wall leave a cell and enter it again. The forward differences must leave out the gap.
void TestNonConvexCells()
{
  const int dims[3] = { 2, 2, 4 };
  auto node = [](int i, int j, int k, int ch)
  {
    const double r = 1.0 + 0.6 * i, a = k * M_PI / 2.0;
    switch (ch)
    {
      case 0:
        return r * std::cos(a);
      case 1:
        return r * std::sin(a);
      case 2:
        return 0.6 * j;
      default:
        return k / 3.0 + 0.2 * (i - 0.5) * (j - 0.5);
    }
  };
  std::vector<std::vector<double>> cells;
  std::vector<double> scratch;
  for (int ck = 0; ck < 3; ++ck)
  {
    cells.emplace_back(64 * 4);
    bv::GridCellControlPoints(
      dims, 0, 0, ck, 4, 1.0, nullptr, node, [](int, int, int) { return true; },
      cells.back().data(), scratch);
  }
  bv::TransferFunctionTable tf = Hue();
  const int size = 64;
  bv::Frame ref, fd;
  const glm::dmat4 view =
    glm::lookAt(glm::dvec3(1.5, -3.5, 3.5), glm::dvec3(0.0, 0.3, 0.3), glm::dvec3(0, 0, 1));
  const glm::dmat4 proj = glm::perspective(glm::radians(40.0), 1.0, 0.5, 20.0);
  ref.Setup(size, size, view, proj);
  fd.Setup(size, size, view, proj);
  bv::ReferenceSettings settings;
  settings.UnitDistance = 0.4;
  settings.ReferenceLength = 4.0;
  bv::RenderStatistics stats;
  RenderReference(cells, tf, settings, ref, stats);
  // Front to back by the nearest control point (the three cells do not overlap in depth order).
  std::vector<float> key;
  for (const auto& c : cells)
  {
    float m = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 64; ++i)
      m = std::min(
        m, static_cast<float>(-(view * glm::dvec4(c[4 * i], c[4 * i + 1], c[4 * i + 2], 1.0)).z));
    key.push_back(m);
  }
  bv::RenderSettings fdSettings;
  fdSettings.UnitDistance = 0.4;
  bv::CellRenderer renderer;
  for (int64_t c : bv::MinZOrder(key))
    renderer.RenderCell(cells[c].data(), tf, fdSettings, fd, fd.Bounds(), stats);
  double worst = 0.0;
  int bad = 0;
  const double psnr = bvtest::FramePsnr(ref, fd,
    [&](double e)
    {
      worst = std::max(worst, e);
      bad += e > 0.05;
    });
  std::printf("non-convex torus cells: PSNR %.1f dB, %d pixels off by > 0.05\n", psnr, bad);
  BV_CHECK(psnr >= 45.0, "non-convex cells: PSNR %.1f dB", psnr);
  BV_CHECK(bad <= 2, "non-convex cells: %d pixels off by more than 0.05 (worst %g)", bad, worst);
}
} // namespace

int main()
{
  TestInversion();
  TestBoxIntervals();
  TestCurvedIntervals();
  TestSlabClosedForm(true);
  TestSlabClosedForm(false);
  TestPerLayer();
  TestConvergence();
  TestOpaqueCut();
  TestAgainstForwardDifferences();
  TestNonConvexCells();
  return BV_TEST_RESULT();
}
