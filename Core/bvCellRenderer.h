// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvCellRenderer.h
 * @brief The window-free core of the volume renderer: one tricubic cell at a time, by 3-D
 * forward differencing and watertight sheet scan conversion, composited front to back into a
 * float RGBA image (VTK-free, C++17 + GLM).
 *
 * The caller sets up a Frame (camera matrices, viewport, the opaque depth already drawn), visits
 * the cells in visibility order (front to back) and calls RenderCell for each. Per cell (Bethel
 * 1993, section 3, with DESIGN.md's changes):
 * - the control points are mapped to clip space once: projection is linear on homogeneous
 *   coordinates, so the forward differences run directly on (x_c, y_c, w_c, depth, data) and a
 *   sample costs one division to project, in parallel and perspective alike;
 * - orient: the parametric axis most along the view ray becomes w (the sheet axis), sheets are
 *   visited from the viewer away;
 * - step counts per axis from the projected length of the control polygons (an upper bound on
 *   the curves' screen length by the convex hull) times the step scale, or fewer where the
 *   cell is flat: the count keeping chords within tolerance of the curves (Flatness: Wang's
 *   bound on second differences in pixels, the clip w's variation and, along w, in data; the
 *   faces in view depth too, FaceFlatness; the data of a face or sheet whose lattice does not
 *   hold them within tolerance are evaluated at each fragment), when
 *   smaller; a face's edges take their own counts and are stitched to its lattice, so that
 *   faces meeting at an edge agree on it (RenderFace); the sheet count also follows the data's
 * variation across the sheets, so a cell seen along w keeps its depth resolution; the counts are
 * capped at MaxSteps across the part of the cell within the image: a cell larger than the image
 * gets proportionally more steps within its faces and sheets, tessellated in tiles of which only
 *   those over the rectangle are computed, so the density on screen survives any zoom and the
 *   work is bounded by the pixels covered;
 * - each sheet is a mesh of micro-quads between its vertices (forward differences; direct
 *   evaluation of the sheet's patch where the lattice is too small to repay their set-up, and
 *   for tiles), scan-converted with the pixel-centre rule (bvRasterizer.h): one hit per pixel
 *   per sheet, no seams; a per-pixel stamp keeps a folded sheet from compositing a pixel twice
 *   (the paper's redundancy test);
 * - the cell's six faces are scan-converted too and give each pixel's entry and exit of the
 *   ray (a face shared with a cell rendered before is taken from it, found by the id the
 *   caller gave it or by its canonical net: SharedById, SharedFaces); the ray's
 *   path through the cell is cut into segments at the sheets' hits, entry and exit included,
 *   so the segments' lengths telescope to the path length through the volume; where a ray
 *   leaves a (non-convex) cell and enters it again (four face hits), the gap between is left
 *   out;
 * - each segment is composited with the transfer function at its mean data value and the
 *   opacity of the mode: Physical 1 - (1 - a)^(ds/u), ds the physical length of the segment
 *   along the view ray and u the unit distance (VTK's ScalarOpacityUnitDistance); PerLayer the
 *   paper's eq. 8 1 - (1 - a)^(dw/N), dw the segment's share of the cell's parametric depth (so
 *   a ray through all n sheets gets n layers of 1 - (1 - a)^(1/n)) and N the thickness of the
 *   non-linear transfer function (1 without it); None the raw table opacity per segment;
 * - segments behind the opaque depth are dropped, a segment that crosses it is cut there;
 *   pixels of accumulated opacity >= EarlyTerminationOpacity take no more.
 */
#ifndef bvCellRenderer_h
#define bvCellRenderer_h

#include "bvBernstein.h"
#include "bvForwardDifference.h"
#include "bvOpacity.h"
#include "bvRasterizer.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

/// Forces inlining where the compiler's heuristics would not (a per-segment call's overhead).
#ifndef BV_ALWAYS_INLINE
#if defined(__GNUC__) || defined(__clang__)
#define BV_ALWAYS_INLINE inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define BV_ALWAYS_INLINE __forceinline
#else
#define BV_ALWAYS_INLINE inline
#endif
#endif

namespace bv
{

enum class OpacityMode
{
  Physical = 0,
  PerLayer = 1,
  None = 2
};

/**
 * Colour and opacity sampled over a scalar range, looked up with linear interpolation; values
 * outside the range clamp to its ends (as VTK's transfer functions do). Straight colour.
 */
class TransferFunctionTable
{
public:
  /// rgba(s, out[4]) is sampled at n >= 2 points spanning [lo, hi].
  template <typename Sampler>
  void Build(int n, double lo, double hi, Sampler&& rgba)
  {
    static std::atomic<uint64_t> serials{ 0 };
    this->Serial = ++serials;
    n = std::max(n, 2);
    if (!(hi > lo))
      hi = lo + 1.0;
    this->Lo = lo;
    this->Hi = hi;
    this->Scale = (n - 1) / (hi - lo);
    this->LoF = static_cast<float>(lo);
    this->ScaleF = static_cast<float>(this->Scale);
    this->Entries = n;
    this->Table.assign(static_cast<size_t>(n) * 10, 0.f);
    this->Visible.assign(static_cast<size_t>(n) + 1, 0);
    for (int i = 0; i < n; ++i)
    {
      float c[4];
      rgba(lo + (hi - lo) * i / (n - 1), c);
      float* t = &this->Table[static_cast<size_t>(i) * 10];
      for (int k = 0; k < 4; ++k)
        t[k] = std::isfinite(c[k]) ? std::min(std::max(c[k], 0.f), 1.f) : 0.f;
      // ln(1 - a), bounded so that a fully opaque entry stays finite.
      t[4] = static_cast<float>(std::log1p(-std::min(static_cast<double>(t[3]), 1.0 - 1e-7)));
      this->Visible[i + 1] = this->Visible[i] + (t[3] > 0.f ? 1 : 0);
    }
    // The level a query of m entries reads, floor(log2 m) (a loop before, most of a query's
    // cost, which the faces' depth term makes for every face and edge).
    this->Levels.assign(static_cast<size_t>(n) + 1, 0);
    for (int m = 2; m <= n; ++m)
      this->Levels[m] = static_cast<uint8_t>(this->Levels[m / 2] + 1);
    // The largest extinction -ln(1 - a) over entries [i, i + 2^l), level l after level l - 1,
    // for MaxExtinction's queries of any interval in two reads: levels up to that of all n.
    const int levels = this->Levels[n] + 1;
    this->Extinction.assign(static_cast<size_t>(levels) * n, 0.f);
    for (int i = 0; i < n; ++i)
      this->Extinction[i] = -this->Table[static_cast<size_t>(i) * 10 + 4];
    for (int l = 1; l < levels; ++l)
    {
      const float* below = &this->Extinction[static_cast<size_t>(l - 1) * n];
      float* level = &this->Extinction[static_cast<size_t>(l) * n];
      for (int i = 0; i + (1 << l) <= n; ++i)
        level[i] = std::max(below[i], below[i + (1 << (l - 1))]);
    }
    this->MaxAll = this->MaxExtinction(lo, hi);
    // The second differences of r, g, b and the extinction relative to the largest at each
    // entry, summed from the start (Nonlinearity).
    this->Bends.assign(static_cast<size_t>(n) + 1, 0.0);
    for (int i = 0; i < n; ++i)
    {
      double bend = 0.0;
      if (i > 0 && i + 1 < n)
      {
        const float* t = &this->Table[static_cast<size_t>(i) * 10];
        for (int k = 0; k < 5; ++k)
        {
          if (k == 3)
            continue; // the opacity: its extinction below
          const double d = (static_cast<double>(t[k - 10]) + t[k + 10]) - 2.0 * t[k];
          bend = std::max(bend, std::fabs(k == 4 ? d / std::max(this->MaxAll, 1e-30) : d));
        }
      }
      this->Bends[i + 1] = this->Bends[i] + bend;
    }
    // Each entry's differences to the next, for the lookup's interpolation (the same float
    // subtraction it would make; the last entry's stay 0, never read).
    for (int i = 0; i + 1 < n; ++i)
    {
      float* t = &this->Table[static_cast<size_t>(i) * 10];
      for (int k = 0; k < 5; ++k)
        t[5 + k] = t[10 + k] - t[k];
    }
  }
  /**
   * True when every lookup (double or float) of a value in [lo, hi] gives opacity 0 and
   * ln(1 - a) = 0: a segment with such data composites nothing in any opacity mode, so a cell
   * whose data lie there (a Bezier solid's data lie within its control values) can be skipped
   * exactly. The interval is widened by the float lookup's rounding (of the value and of the
   * table's origin) and by one entry each side; false on NaN.
   */
  bool Transparent(double lo, double hi) const
  {
    int i0 = 0, i1 = 0;
    if (this->Entries < 2 || !(lo <= hi) || !this->EntrySpan(lo, hi, i0, i1))
      return false;
    return this->Visible[i1 + 1] == this->Visible[i0];
  }
  /// out = r, g, b, a, ln(1 - a) at s.
  void Lookup(double s, float out[5]) const { this->LookupAt((s - this->Lo) * this->Scale, out); }
  /// The same in float (the renderer's segments, whose data values are float).
  void Lookup(float s, float out[5]) const { this->LookupAt((s - this->LoF) * this->ScaleF, out); }
  double GetRangeMin() const { return this->Lo; }
  /// The table's largest extinction (MaxExtinction over its whole range).
  double GetMaxExtinction() const { return this->MaxAll; }
  /// A number no other Build in this process has given (0 before the first): faces kept by a
  /// CellRenderer are given back under the table they were computed with only.
  uint64_t GetSerial() const { return this->Serial; }
  /**
   * The largest extinction -ln(1 - a) any lookup (double or float) of a value in [lo, hi]
   * gives: the interpolation is linear between entries, so the largest of the entries
   * spanning the interval, widened by the float lookup's rounding and by one entry each side
   * (as Transparent). The whole table's for NaN or reversed bounds; 0 for an empty table.
   */
  double MaxExtinction(double lo, double hi) const
  {
    const int n = this->Entries;
    if (n < 2)
      return 0.0;
    int i0, i1;
    this->SpanOrAll(lo, hi, i0, i1);
    const int l = this->Levels[static_cast<size_t>(i1 - i0 + 1)];
    const float* level = &this->Extinction[static_cast<size_t>(l) * n];
    return std::max(level[i0], level[i1 + 1 - (1 << l)]);
  }
  /**
   * How far r, g, b and the extinction relative to the table's largest depart from linear over
   * [lo, hi] at most, as the lookup interpolates them: half the span in entries times the sum
   * of their largest second differences at the entries within it (the slope of a piecewise
   * linear function varies by that sum, and it departs from its chord by at most half its
   * length times that). A segment's data running linearly within [lo, hi] then composites its
   * midpoint's colour and extinction within this of the mean over its data. The whole
   * table's for NaN or reversed bounds; 0 for an empty table.
   */
  double Nonlinearity(double lo, double hi) const
  {
    if (this->Entries < 3)
      return 0.0;
    int i0, i1;
    this->SpanOrAll(lo, hi, i0, i1);
    // The entries i0 + 1 .. i1 - 1 within the span bend it.
    const double bends = i1 - i0 >= 2 ? this->Bends[i1] - this->Bends[i0 + 1] : 0.0;
    return 0.5 * (i1 - i0) * std::max(bends, 0.0);
  }
  double GetRangeMax() const { return this->Hi; }
  int GetSize() const { return this->Entries; }
  bool Empty() const { return this->Entries < 2; }

private:
  /// The entries [i0, i1] whose interpolation any lookup (double or float) of a value in
  /// [lo, hi] reads: the interval widened by the float lookup's rounding (of the value and of
  /// the table's origin), clamped to the table and widened by one entry each side. False (i0,
  /// i1 unset) where the clamped interval is empty or NaN. Entries >= 2.
  bool EntrySpan(double lo, double hi, int& i0, int& i1) const
  {
    auto size = [](double x) { return std::isfinite(x) ? std::fabs(x) : 0.0; };
    const double round = 4.0 * std::numeric_limits<float>::epsilon() *
      std::max({ size(lo), size(hi), std::fabs(this->Lo), std::fabs(this->Hi) });
    const double last = this->Entries - 1;
    const double x0 = std::min(std::max((lo - round - this->Lo) * this->Scale, 0.0), last);
    const double x1 = std::min(std::max((hi + round - this->Lo) * this->Scale, 0.0), last);
    if (!(x0 <= x1))
      return false;
    i0 = std::max(static_cast<int>(x0) - 1, 0);
    i1 = std::min(static_cast<int>(x1) + 2, this->Entries - 1);
    return true;
  }
  /// EntrySpan, or the whole table for NaN, reversed or empty bounds.
  void SpanOrAll(double lo, double hi, int& i0, int& i1) const
  {
    if (!(lo <= hi) || !this->EntrySpan(lo, hi, i0, i1))
    {
      i0 = 0;
      i1 = this->Entries - 1;
    }
  }
  /// The table at x, in entries from its start (computed in T).
  template <typename T>
  void LookupAt(T x, float out[5]) const
  {
    if (!(x > T(0)))
      x = T(0); // also NaN
    const T last = static_cast<T>(this->Entries - 1);
    if (x >= last)
      x = last;
    const int i = std::min(static_cast<int>(x), this->Entries - 2);
    const float f = static_cast<float>(x - static_cast<T>(i));
    const float* a = &this->Table[static_cast<size_t>(i) * 10];
    for (int k = 0; k < 5; ++k)
      out[k] = a[k] + f * a[k + 5];
  }
  std::vector<float> Table; // per entry r, g, b, a, ln(1 - a), then their differences to the next
  std::vector<int> Visible; // entries [0, i) of opacity > 0, for Transparent
  std::vector<float> Extinction; // -ln(1 - a) maxima over 2^l entries, level by level
  std::vector<uint8_t> Levels;   // floor(log2 m) for spans of m = 1 .. Entries entries
  std::vector<double> Bends;     // second differences summed over entries [0, i) (Nonlinearity)
  double Lo = 0.0, Hi = 1.0, Scale = 1.0, MaxAll = 0.0;
  uint64_t Serial = 0;
  float LoF = 0.f, ScaleF = 1.f;
  int Entries = 0;
};

struct RenderSettings
{
  OpacityMode Opacity = OpacityMode::Physical;
  double UnitDistance = 1.0; ///< ScalarOpacityUnitDistance (Physical)
  double StepScale = 1.0;    ///< steps per pixel of projected control polygon; > 0
  double Thickness = 1.0;    ///< PerLayer: N of the non-linear transfer function, 1 = eq. 8
  int MaxSteps = 256;        ///< per axis, across the part of a cell within the image
  /// Sheets per cell at least this many times the data's relative variation across them.
  double SheetsPerDataRange = 32.0;
  /// Fewer steps than one per pixel where a cell is flat (CellRenderer::Flatness).
  bool AdaptiveSteps = true;
  /// A face's fragments kept for the neighbour that shares it (SharedFaces).
  bool ShareFaces = true;
};

/// Render statistics, accumulated over RenderCell calls.
struct RenderStatistics
{
  long long Cells = 0;      ///< cells rendered (not culled)
  long long Culled = 0;     ///< cells outside the rectangle, hidden or saturated
  long long Invalid = 0;    ///< cells with non-finite control points
  long long Samples = 0;    ///< forward-difference samples (sheet vertices) evaluated
  long long Composited = 0; ///< segments composited
  long long Redundant = 0;  ///< sheet hits of a pixel already hit by that sheet
  long long Hidden = 0;     ///< segments behind opaque geometry or into saturated pixels
  long long Overflows = 0;  ///< deferred fragments composited early (MaxFragments reached)
  void Add(const RenderStatistics& o)
  {
    this->Cells += o.Cells;
    this->Culled += o.Culled;
    this->Invalid += o.Invalid;
    this->Samples += o.Samples;
    this->Composited += o.Composited;
    this->Redundant += o.Redundant;
    this->Hidden += o.Hidden;
    this->Overflows += o.Overflows;
  }
};

/**
 * The image and camera of one render: premultiplied float RGBA, the opaque depth already drawn
 * and the depth of the first composited segment (view depth, +inf where none), per pixel.
 * Pixel (x, y) is Color[y * Width + x], y up.
 */
struct Frame
{
  int Width = 0, Height = 0;
  glm::dmat4 WorldToView{ 1.0 }, ViewToClip{ 1.0 };
  glm::dmat4 WorldToClip{ 1.0 }; ///< ViewToClip * WorldToView (Setup)
  bool Parallel = false;
  double NearDepth = 0.0; ///< view depth of the near plane
  std::vector<Pixel> Color;
  std::vector<float> OpaqueDepth, FrontDepth;
  std::vector<float> RayFactor; ///< physical length per unit of view depth along each pixel's ray
  double MaxRayFactor = 1.0;    ///< the largest of RayFactor (Setup)
  /// A number no other Setup in this process has given: faces kept by their ids
  /// (RenderCell's faceIds) are only given back within the frame that computed them.
  uint64_t Serial = 0;

  /// Computes the transforms and the rays' factors and clears the image: no colour, no opaque
  /// depth, no segment yet.
  void Setup(int width, int height, const glm::dmat4& worldToView, const glm::dmat4& viewToClip)
  {
    static std::atomic<uint64_t> serials{ 0 };
    this->Serial = ++serials;
    this->Width = std::max(width, 0);
    this->Height = std::max(height, 0);
    this->WorldToView = worldToView;
    this->ViewToClip = viewToClip;
    this->WorldToClip = viewToClip * worldToView;
    // glm is column-major: the clip w row is (P[0][3], P[1][3], P[2][3], P[3][3]).
    this->Parallel = viewToClip[0][3] == 0.0 && viewToClip[1][3] == 0.0 &&
      viewToClip[2][3] == 0.0 && viewToClip[3][3] != 0.0;
    const glm::dmat4 inv = glm::inverse(viewToClip);
    auto unproject = [&inv](double x, double y, double z)
    {
      const glm::dvec4 p = inv * glm::dvec4(x, y, z, 1.0);
      return glm::dvec3(p) / p.w;
    };
    this->NearDepth = -unproject(0.0, 0.0, -1.0).z;
    const size_t n = static_cast<size_t>(this->Width) * this->Height;
    this->Color.assign(n, Pixel{});
    this->OpaqueDepth.assign(n, std::numeric_limits<float>::infinity());
    this->FrontDepth.assign(n, std::numeric_limits<float>::infinity());
    // A pixel's ray in view space is where clip x and y are nx and ny times clip w: the line
    // of the planes (row x - nx row w) . p = 0 and (row y - ny row w) . p = 0, along the cross
    // product of their normals. Its factor depends on the image's size and those rows alone,
    // not on the depth row (the clipping planes): a frame of the same ones keeps its factors
    // (they were a serial 3.4 ms at 512^2 through the inverse, 2% of a blunt fin frame on two
    // threads; the float factors are the same bits). vtkCamera computes the rows x and y
    // through the near distance, so a new clipping range changes their last bit about every
    // other time: the factors are then computed again (1.55 ms).
    const glm::dvec3 rows[3] = { glm::dvec3(viewToClip[0][0], viewToClip[1][0], viewToClip[2][0]),
      glm::dvec3(viewToClip[0][1], viewToClip[1][1], viewToClip[2][1]),
      glm::dvec3(viewToClip[0][3], viewToClip[1][3], viewToClip[2][3]) };
    if (this->RayFactor.size() == n && this->RaysWidth == this->Width &&
      this->RaysRows[0] == rows[0] && this->RaysRows[1] == rows[1] && this->RaysRows[2] == rows[2])
      return;
    this->RaysWidth = -1; // until computed
    this->RayFactor.assign(n, 1.f);
    this->MaxRayFactor = 1.0;
    for (int y = 0; y < this->Height; ++y)
    {
      const double ny = 2.0 * (y + 0.5) / this->Height - 1.0;
      const glm::dvec3 b = rows[1] - ny * rows[2];
      for (int x = 0; x < this->Width; ++x)
      {
        const double nx = 2.0 * (x + 0.5) / this->Width - 1.0;
        const glm::dvec3 d = glm::cross(rows[0] - nx * rows[2], b);
        const double f = std::fabs(d.z) > 0.0 ? glm::length(d) / std::fabs(d.z) : 1.0;
        this->RayFactor[static_cast<size_t>(y) * this->Width + x] = static_cast<float>(f);
        this->MaxRayFactor = std::max(this->MaxRayFactor, static_cast<double>(f));
      }
    }
    this->RaysWidth = this->Width;
    for (int r = 0; r < 3; ++r)
      this->RaysRows[r] = rows[r];
  }
  /// Screen position in pixels (sx, sy) of a clip-space point (xc, yc, wc) with wc > 0: one
  /// division for both (two were 1% of a combustor frame).
  void Screen(double xc, double yc, double wc, double& sx, double& sy) const
  {
    const double half = 0.5 / wc;
    sx = (xc * half + 0.5) * this->Width;
    sy = (yc * half + 0.5) * this->Height;
  }
  PixelRect Bounds() const { return PixelRect{ 0, 0, this->Width, this->Height }; }
  /// The image's diagonal in pixels.
  double Diagonal() const
  {
    return std::sqrt(static_cast<double>(this->Width) * this->Width +
      static_cast<double>(this->Height) * this->Height);
  }

private:
  int RaysWidth = -1;       // the width RayFactor was computed for (-1: none)
  glm::dvec3 RaysRows[3]{}; // and the projection's rows x, y and w (their x, y, z)
};

/// A fragment of a face kept for the neighbour that shares the face (SharedFaces).
struct FaceFragment
{
  int X, Y;
  float D, S;
};

/**
 * What, besides the face itself, decides its step counts and fragments in both keys below: the
 * cell's step cap, whether it lies in front of the near plane, its flatness range (< 0 without),
 * the depth scale of the faces' depth term (CellRenderer::FaceDepthScale), the step scale and
 * the rectangle; and the transfer function table, whose extinction the depth term reads (not
 * in the keys: a CellRenderer forgets its kept faces when the table is built anew).
 */
struct FaceContext
{
  int Steps; // the step cap (>= 1), negative behind the near plane
  int Rect[4];
  float Depth;         // the chords' view-depth tolerance per extinction (0: none)
  double Tolerance[2]; // the flatness range and the step scale
  void Set(
    bool allInFront, int maxSteps, double range, float depth, double scale, const PixelRect& r)
  {
    this->Steps = allInFront ? maxSteps : -maxSteps;
    this->Rect[0] = r.X0;
    this->Rect[1] = r.Y0;
    this->Rect[2] = r.X1;
    this->Rect[3] = r.Y1;
    this->Depth = depth;
    this->Tolerance[0] = range;
    this->Tolerance[1] = scale;
  }
  bool operator==(const FaceContext& o) const
  {
    return this->Steps == o.Steps && std::memcmp(this->Rect, o.Rect, sizeof(this->Rect)) == 0 &&
      std::memcmp(&this->Depth, &o.Depth, sizeof(this->Depth)) == 0 &&
      std::memcmp(this->Tolerance, o.Tolerance, sizeof(this->Tolerance)) == 0;
  }
};

/// The corners of a 4 x 4 face net, a + 4 b.
inline constexpr int NetCorners[4] = { 0, 3, 12, 15 };

/**
 * A face identified by its canonical control net (clip x, y, w, depth, data; its corners
 * exactly, the other 12 points by a 64-bit hash) and what decides its step counts with it, the
 * rectangle and the image, which together determine its fragments exactly. A key is the face
 * (Face) and what it shares with most faces of a frame (Common): a store keeps the latter once.
 */
struct FaceNetKey
{
  struct Face
  {
    double Corners[4][5];
    uint64_t NetHash; // the other 12 control points
    bool operator==(const Face& o) const
    {
      return this->NetHash == o.NetHash &&
        std::memcmp(this->Corners, o.Corners, sizeof(this->Corners)) == 0;
    }
  };
  struct Common
  {
    FaceContext Context;
    int Size[2];
    double Near; // the near plane decides which vertices are valid
    bool operator==(const Common& o) const
    {
      return this->Context == o.Context &&
        std::memcmp(this->Size, o.Size, sizeof(this->Size)) == 0 &&
        std::memcmp(&this->Near, &o.Near, sizeof(this->Near)) == 0;
    }
  };
  Face F;
  Common C;
  uint64_t Hash = 0; // of the face
  /// The canonical net and what, with it, decides the face's step counts and fragments:
  /// the cell's flatness range (< 0 without), depth tolerance, step scale and cap, whether it lies
  /// in front of the near plane, the rectangle and the frame.
  template <int NF>
  void Set(const double (*net)[NF], bool allInFront, int maxSteps, double range, float depth,
    double scale, const PixelRect& r, const Frame& frame)
  {
    int corner = 0;
    for (int i : NetCorners)
    {
      for (int ch = 0; ch < 5; ++ch)
        this->F.Corners[corner][ch] = net[i][ch];
      ++corner;
    }
    // The other 12 points by a multiplicative hash of their words: each step is a
    // bijection of the state, so nets differing in one word always differ in it.
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (int i : { 1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 13, 14 })
      for (int ch = 0; ch < 5; ++ch)
      {
        uint64_t w;
        std::memcpy(&w, &net[i][ch], sizeof(w));
        h = (h ^ w) * 0xff51afd7ed558ccdull;
      }
    this->F.NetHash = h ^ (h >> 32);
    this->C.Context.Set(allInFront, maxSteps, range, depth, scale, r);
    this->C.Size[0] = frame.Width;
    this->C.Size[1] = frame.Height;
    this->C.Near = frame.NearDepth;
    uint64_t c;
    std::memcpy(&c, &this->F.Corners[0][0], sizeof(c));
    this->Hash = this->F.NetHash ^ (c * 0xc4ceb9fe1a85ec53ull);
  }
};

/**
 * A face identified by the id its cells gave it (RenderCell's faceIds: the same in both cells
 * of the face, no other face's within the frame) and what, with its control net, decides its
 * fragments: the frame (its Serial), the cell's step cap and near-plane state, the flatness
 * range and depth tolerance, the step scale and the rectangle (Common: the same for the faces
 * of a band, kept once by a store, whose entries are then 32 bytes).
 */
struct FaceIdKey
{
  using Face = int64_t;
  struct Common
  {
    uint64_t Serial;
    FaceContext Context;
    bool operator==(const Common& o) const
    {
      return this->Serial == o.Serial && this->Context == o.Context;
    }
  };
  Face F = -1;
  Common C;
  uint64_t Hash = 0; // of the id
  void Set(int64_t id, bool allInFront, int maxSteps, double range, float depth, double scale,
    const PixelRect& r, const Frame& frame)
  {
    this->F = id;
    this->C.Serial = frame.Serial;
    this->C.Context.Set(allInFront, maxSteps, range, depth, scale, r);
    // Runs of 2^16 ids (ids of cells next to each other in the grid) keep their order in the
    // index, the runs scattered: the visibility order takes neighbouring cells in turn, whose
    // faces are then looked up and kept in the same few cache lines.
    const uint64_t u = static_cast<uint64_t>(id);
    const uint64_t h = (u >> 16) * 0x9e3779b97f4a7c15ull;
    this->Hash = u + (h ^ (h >> 32));
  }
};

/**
 * The fragments of faces rendered by one cell, kept for the neighbour that shares the face,
 * by key (FaceNetKey, FaceIdKey). Each face is given back once (a face has two cells) and
 * dropped; the oldest are dropped beyond MaxFragments (16 bytes each), so memory stays bounded
 * whatever the order of the cells.
 */
template <typename KeyT>
class FaceStore
{
public:
  using Key = KeyT;
  using Fragment = FaceFragment;

  /// Fragments kept at most over all faces (default 256 k, 4 MB), in a ring grown as it
  /// fills: the oldest are overwritten, and their faces computed again by the neighbour. A face
  /// of more fragments is not kept.
  size_t MaxFragments = size_t(1) << 18;
  /// Faces kept at most, also in a ring: by default 16 k by control net (their entries
  /// 3 MB), 64 k by id (2 MB; the faces between the cells rendered and those to come, about
  /// three per cell of a grid's cross-section, stay kept on a 128^3 grid).
  size_t MaxFaces = std::is_same<KeyT, FaceIdKey>::value ? size_t(1) << 16 : size_t(1) << 14;
  /// Faces given back to their second cell.
  long long Hits = 0;
  /// Faces whose control points' screen box is smaller (pixels) are not kept: computing them
  /// again is cheaper.
  static constexpr double MinPixels = 64.0;
  /// ... unless their lattices have this many quads at least (then found after their step
  /// counts).
  static constexpr int MinQuads = 6;

  /// The face kept for key (its fragments and their count), or -1. Nothing is allocated
  /// while keeping and finding faces once the rings have grown.
  long Find(const Key& key) const
  {
    const long e = this->Lookup(key, this->CommonOf(key));
    return e >= 0 && this->Intact(e) ? e : -1;
  }
  const Fragment* Fragments(long face) const
  {
    return this->Ring.data() + this->Entries[static_cast<size_t>(face)].Start % this->Cap;
  }
  /// Forgets every face, keeping the memory (for the next band on the same thread).
  void Reset()
  {
    std::fill(this->Index.begin(), this->Index.end(), EmptySlot);
    this->Entries.clear();
    this->Commons.clear();
    this->Head = 0;
    this->Kept = 0;
  }
  size_t Count(long face) const { return this->Entries[static_cast<size_t>(face)].Count; }
  /// Bytes held (the rings, the pending face and the index, as allocated).
  size_t MemorySize() const
  {
    return (this->Ring.capacity() + this->Pending.capacity()) * sizeof(Fragment) +
      this->Entries.capacity() * sizeof(Entry) + this->Index.capacity() * sizeof(uint64_t) +
      this->Commons.capacity() * sizeof(typename Key::Common);
  }
  /// Drops a face found (its second cell has taken it).
  void Release(long face) { this->Unindex(face); }
  /// An empty list to fill with a face's fragments, then Keep(key).
  std::vector<Fragment>& Begin()
  {
    this->Pending.clear();
    return this->Pending;
  }
  void Keep(const Key& key)
  {
    const size_t n = this->Pending.size();
    const size_t cap = std::max<size_t>(this->MaxFragments, 1);
    const size_t faces = std::min<size_t>(std::max<size_t>(this->MaxFaces, 1), size_t(1) << 31);
    if (n > cap)
    {
      if (this->Pending.capacity() > cap)
        std::vector<Fragment>().swap(this->Pending);
      return;
    }
    if (this->Cap != cap || this->Faces != faces)
    {
      // (Re)start for these limits. The rings grow as they fill, up to the limits; the index
      // is at most half full.
      this->Reset();
      this->Cap = cap;
      this->Faces = faces;
      size_t slots = 2;
      while (slots < 2 * faces)
        slots *= 2;
      this->Index.assign(slots, EmptySlot);
      // Reserved (up to the default limits), not yet touched: the rings then grow in place,
      // without a copy that holds both the old and the new one.
      this->Ring.reserve(std::min(cap, size_t(1) << 18));
      this->Entries.reserve(std::min(faces, size_t(1) << 16));
    }
    const uint32_t common = this->AddCommon(key);
    const long old = this->Lookup(key, common);
    if (old >= 0)
    {
      if (this->Intact(old))
        return;           // kept already
      this->Unindex(old); // its fragments overwritten
    }
    // The face's fragments contiguous in the ring: past its end, it starts over.
    if (this->Head % cap + n > cap)
      this->Head += cap - this->Head % cap;
    const size_t at = this->Head % cap;
    if (this->Ring.size() < at + n)
      this->Ring.resize(std::min(cap, std::max(at + n, 2 * this->Ring.size())));
    std::copy(this->Pending.begin(), this->Pending.end(), this->Ring.begin() + at);
    const long e = static_cast<long>(this->Kept % faces);
    if (static_cast<size_t>(e) == this->Entries.size())
      this->Entries.emplace_back();
    else if (this->Entries[static_cast<size_t>(e)].Indexed)
      this->Unindex(e); // the oldest face gives its place
    Entry& entry = this->Entries[static_cast<size_t>(e)];
    entry.F = key.F;
    entry.Common = common;
    entry.HashLow = static_cast<uint32_t>(key.Hash);
    entry.Start = this->Head;
    entry.Count = static_cast<uint32_t>(n);
    this->Head += n;
    ++this->Kept;
    const size_t mask = this->Index.size() - 1;
    size_t slot = key.Hash & mask;
    while (this->Index[slot] != EmptySlot)
      slot = (slot + 1) & mask;
    this->Index[slot] = Slot(key.Hash, e);
    entry.Indexed = true;
  }

private:
  struct Entry
  {
    typename Key::Face F;
    uint64_t Start = 0; // the first fragment's position in the ring, counted from the start
    uint32_t Count = 0;
    uint32_t Common = 0;  // the key's Common, in Commons
    uint32_t HashLow = 0; // the low 32 bits of the key's hash (its home slot)
    bool Indexed = false;
  };
  /// The keys' Common parts, each once (a band's faces have one or two), at most MaxCommons:
  /// one more forgets every face. The last found is tried first.
  static constexpr size_t MaxCommons = 64;
  static constexpr uint32_t NoCommon = ~uint32_t(0);
  std::vector<typename Key::Common> Commons;
  mutable uint32_t LastCommon = 0;
  /// The place of key.C in Commons, added where missing.
  uint32_t AddCommon(const Key& key)
  {
    const uint32_t c = this->CommonOf(key);
    if (c != NoCommon)
      return c;
    if (this->Commons.size() >= MaxCommons)
      this->Reset();
    this->Commons.push_back(key.C);
    return this->LastCommon = static_cast<uint32_t>(this->Commons.size() - 1);
  }
  /// The place of key.C in Commons, or NoCommon.
  uint32_t CommonOf(const Key& key) const
  {
    const size_t n = this->Commons.size();
    if (this->LastCommon < n && this->Commons[this->LastCommon] == key.C)
      return this->LastCommon;
    for (size_t c = 0; c < n; ++c)
      if (this->Commons[c] == key.C)
        return this->LastCommon = static_cast<uint32_t>(c);
    return NoCommon;
  }
  /// An index slot: the low 32 bits of its face's hash (which hold its home slot: the index
  /// has at most 2^32 slots) above the face's entry, so that probing past other faces and
  /// finding none reads the index alone, not their entries (on a 128^3 grid the entries of
  /// the faces kept span megabytes: each read was a cache miss).
  static uint64_t Slot(uint64_t hash, long e) { return (hash << 32) | static_cast<uint32_t>(e); }
  static long SlotEntry(uint64_t slot) { return static_cast<long>(slot & 0xffffffffu); }
  static constexpr uint64_t EmptySlot = ~uint64_t(0);
  /// The indexed face of key, intact or not, or -1 (common: CommonOf(key)).
  long Lookup(const Key& key, uint32_t common) const
  {
    if (this->Index.empty() || common == NoCommon)
      return -1;
    const size_t mask = this->Index.size() - 1;
    const uint64_t tag = key.Hash << 32;
    for (size_t slot = key.Hash & mask;; slot = (slot + 1) & mask)
    {
      const uint64_t s = this->Index[slot];
      if (s == EmptySlot)
        return -1;
      if ((s & ~uint64_t(0xffffffffu)) != tag)
        continue;
      const long e = SlotEntry(s);
      const Entry& entry = this->Entries[static_cast<size_t>(e)];
      if (entry.Common == common && entry.F == key.F)
        return e;
    }
  }
  /// True while no later face has overwritten face e's fragments.
  bool Intact(long e) const
  {
    return this->Head - this->Entries[static_cast<size_t>(e)].Start <= this->Cap;
  }
  /// Removes face e from the index (linear probing: the entries after it move back into place).
  void Unindex(long e)
  {
    Entry& entry = this->Entries[static_cast<size_t>(e)];
    if (!entry.Indexed)
      return;
    entry.Indexed = false;
    const size_t mask = this->Index.size() - 1;
    size_t slot = entry.HashLow & mask;
    while (SlotEntry(this->Index[slot]) != e)
      slot = (slot + 1) & mask;
    for (size_t next = (slot + 1) & mask;; next = (next + 1) & mask)
    {
      const uint64_t f = this->Index[next];
      if (f == EmptySlot)
        break;
      // f may move back to slot when its home is not within (slot, next].
      const size_t home = (f >> 32) & mask;
      if (((next - home) & mask) >= ((next - slot) & mask))
      {
        this->Index[slot] = f;
        slot = next;
      }
    }
    this->Index[slot] = EmptySlot;
  }
  std::vector<Fragment> Ring, Pending;
  std::vector<Entry> Entries;
  std::vector<uint64_t> Index;
  uint64_t Head = 0, Kept = 0;
  size_t Cap = 0, Faces = 0; // the limits the rings and index were set up for
};
using SharedFaces = FaceStore<FaceNetKey>;
using SharedFaceIds = FaceStore<FaceIdKey>;

/// The eight symmetries of a 4 x 4 face net (optional transpose after flips of a and b, as
/// sym's bits 4, 1 and 2): FaceSymmetry.At[sym][a + 4 b] is the net position mapped there.
struct FaceSymmetryTable
{
  int8_t At[8][16];
};
constexpr FaceSymmetryTable MakeFaceSymmetryTable()
{
  FaceSymmetryTable t{};
  for (int sym = 0; sym < 8; ++sym)
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a)
      {
        int sa = (sym & 1) ? 3 - a : a, sb = (sym & 2) ? 3 - b : b;
        if (sym & 4)
        {
          const int t0 = sa;
          sa = sb;
          sb = t0;
        }
        t.At[sym][a + 4 * b] = static_cast<int8_t>(sa + 4 * sb);
      }
  return t;
}
inline constexpr FaceSymmetryTable FaceSymmetry = MakeFaceSymmetryTable();

/// A sheet's fragment (x, y, depth, u, v) of vertices carrying their parameters
/// (CellRenderer::SetParams), given to fragment with the data of the sheet's patch there (the
/// patch held by value).
template <typename Fragment>
auto Evaluating(const CubicPatchPowers& data, Fragment&& fragment)
{
  return [data, fragment](int x, int y, float d, float u, float v)
  { fragment(x, y, d, static_cast<float>(data.At(u, v)), 0.f); };
}

/**
 * Renders cells into a Frame. One instance per thread; RenderCell writes only the pixels of
 * the rectangle it is given, so threads may share a Frame with disjoint rectangles.
 */
class CellRenderer
{
public:
  /// RenderCell's faceIds: a face that is not shared (the grid's boundary), a face keyed by its
  /// control net.
  static constexpr int64_t NotShared = -2, UnknownFace = -1;
  /// Channels of a control point: clip x, y, w, view depth, data, the parametric w of the
  /// sheet axis (the forward differences run on the first five, face meshes on the first NF),
  /// and its screen x, y in pixels (for step counts; set when the cell is in front of the near
  /// plane).
  static constexpr int NC = 8, NF = 6;

  /**
   * Renders one cell whose 64 control points of 4 channels (x, y, z, data; world coordinates)
   * are laid out as in bvBernstein.h, under what the frame holds, within rect. Returns false
   * (and counts it Invalid) when a control point is not finite.
   *
   * faceIds, when given, names the cell's six faces (2 axis + side, side 1 at parametric
   * coordinate 1 of the axis): an id >= 0 the same in both cells of a face and no other face's
   * within the frame (the caller guarantees that both pass the same face control net), so a
   * face is kept and found by its id (SharedById) whatever its size, without its canonical net;
   * NotShared for a face on the boundary (no second cell: not kept), UnknownFace to key it by
   * its net (SharedFaces). Faces kept by id are told apart across frames by the frame's Serial
   * only: set a frame up (Frame::Setup) for each new camera or new cells, or Reset SharedById
   * (a Frame never set up, Serial 0, has its ids ignored). A table built anew (its Serial)
   * forgets both stores.
   */
  bool RenderCell(const double* ctrl, const TransferFunctionTable& tf,
    const RenderSettings& settings, Frame& frame, const PixelRect& rect, RenderStatistics& stats,
    const int64_t* faceIds = nullptr)
  {
    const PixelRect clip = rect.Intersect(frame.Bounds());
    if (clip.Empty() || tf.Empty())
    {
      ++stats.Culled;
      return true;
    }
    // A face's step counts depend on the table (the depth term's extinction), which the kept
    // faces' keys do not hold: a new table forgets them.
    if (tf.GetSerial() != this->TableSerial)
    {
      this->Shared.Reset();
      this->SharedById.Reset();
      this->TableSerial = tf.GetSerial();
    }
    // 1-2. Control points to clip space and view depth; screen bounds.
    double cp[64 * NC];
    bool allInFront = true;
    double minDepth = 0.0;
    PixelRect box;
    if (!Transform(ctrl, frame, clip, cp, box, minDepth, allInFront))
    {
      ++stats.Invalid;
      return false;
    }
    if (box.Empty() || this->Covered(frame, box, minDepth))
    {
      ++stats.Culled;
      return true;
    }
    ++stats.Cells;

    // 3. Orientation: w is the axis most along the view ray, sheet 0 nearest the viewer.
    bool away = true;
    const int w = SheetAxis(ctrl, frame, away);
    const int u = w == 0 ? 1 : 0;
    const int v = 3 - u - w;
    const int axes[3] = { u, v, w };
    const bool flip[3] = { false, false, !away };
    double oc[64 * NC];
    PermuteSolid(cp, NC, axes, flip, oc);
    for (int i = 0; i < 64; ++i)
      oc[NC * i + 5] = (i / 16) / 3.0; // Bezier coefficients of the linear function w

    // 4. Step counts. The rows' chord lengths and second differences are kept for the faces
    // (ControlRows), whose rows they are.
    ControlRows rows;
    double screenLen[3] = { 0, 0, 0 }, dataVar = 0.0;
    double dataLo = std::numeric_limits<double>::infinity(), dataHi = -dataLo; // all 64 points
    double chords = 0.0; // NaN where a chord is (screen positions beyond double's range)
    bool measured[3] = { false, false, false };
    // The chords of the rows along an axis, in front of the near plane (a cell reaching behind
    // it takes the maximum anyway).
    auto measure = [&](int axis)
    {
      measured[axis] = true;
      if (!allInFront)
        return;
      int st[3];
      AxisStrides(axis, st);
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
        {
          double s = 0.0;
          const int first = j * st[1] + k * st[2];
          const double* row = oc + NC * first;
          for (int i = 0; i < 3; ++i)
          {
            const double* a = row + NC * i * st[0];
            const double d = ScreenDistance(a, a + NC * st[0]);
            rows.Chord[axis][first][i] = d;
            s += d;
          }
          screenLen[axis] = std::max(screenLen[axis], s);
          chords += s;
        }
    };
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
      {
        const double* row = oc + NC * (i + 4 * j);
        double dv = 0.0;
        for (int k = 0; k < 3; ++k)
          dv += std::fabs(row[NC * 16 * (k + 1) + 4] - row[NC * 16 * k + 4]);
        dataVar = std::max(dataVar, dv);
        for (int k = 0; k < 4; ++k)
        {
          dataLo = std::min(dataLo, row[NC * 16 * k + 4]);
          dataHi = std::max(dataHi, row[NC * 16 * k + 4]);
        }
      }
    measure(2);
    // With adaptive steps, a direction u or v flat enough for one step takes one whatever its
    // chords: they are measured only where it is not, or where the faces need them (below).
    // The w rows hold every control point: their chords finite, so is every screen position,
    // and no chord of u or v is NaN.
    const bool lazy = settings.AdaptiveSteps && allInFront && std::isfinite(chords);
    if (!lazy)
    {
      measure(0);
      measure(1);
    }
    const double scale = settings.StepScale > 0.0 ? settings.StepScale : 1.0;
    // A cell reaching behind the near plane has no bounded projection: it gets the maximum,
    // itself bounded by the image (half its larger side, at least 8), so that a camera inside
    // the volume costs work in proportion to the pixels, not MaxSteps^3 per cell.
    const int maxSteps = allInFront ? std::max(settings.MaxSteps, 1)
                                    : std::min(std::max(settings.MaxSteps, 1),
                                        std::max(8, std::max(frame.Width, frame.Height) / 2));
    // A cell larger than the image gets proportionally more steps within its sheets (StepCap),
    // so that the part within the image keeps its density however far the camera zooms in; it
    // is then rendered in tiles of the lattice, of which only those over rect are computed
    // (DirectSheets). The sheets a ray crosses do not grow with the zoom: they stay capped.
    const double diag = frame.Diagonal();
    auto steps = [&](double n, double len)
    { return StepCount(n, allInFront ? StepCap(len, diag, maxSteps) : maxSteps, allInFront); };
    const double range = tf.GetRangeMax() - tf.GetRangeMin();
    // Where the cell is flat, fewer steps than one per pixel keep the chords within tolerance
    // of the curves (Flatness): the count of a direction is the smaller of the two.
    double flat[3] = { screenLen[0] * scale, screenLen[1] * scale, screenLen[2] * scale };
    double w0 = 1e300, w1 = 0.0; // clip w of the control points (adaptive steps)
    double dcurv[3] = { 0, 0, 0 };
    if (settings.AdaptiveSteps && allInFront)
    {
      double curv[3] = { 0, 0, 0 };
      for (int axis = 0; axis < 3; ++axis)
      {
        int st[3];
        AxisStrides(axis, st);
        const int step = NC * st[0];
        for (int j = 0; j < 4; ++j)
          for (int k = 0; k < 4; ++k)
          {
            const int first = j * st[1] + k * st[2];
            const double* a = oc + NC * first;
            double& c = rows.Curv[axis][first];
            double& dc = rows.DataCurv[axis][first];
            c = dc = 0.0;
            SecondDifference(a, a + step, a + 2 * step, c, dc);
            SecondDifference(a + step, a + 2 * step, a + 3 * step, c, dc);
            curv[axis] = std::max(curv[axis], c);
            dcurv[axis] = std::max(dcurv[axis], dc);
          }
      }
      // The twists of the (u, v) nets: a sheet's quads are split into triangles.
      for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i)
          {
            const double* p00 = oc + NC * (i + 4 * j + 16 * k);
            double t2, d, t;
            TwistTerms(p00, p00 + NC, p00 + 4 * NC, p00 + 5 * NC, t2, d, t);
            for (int dir = 0; dir < 2; ++dir)
            {
              curv[dir] = std::max(curv[dir], t2);
              dcurv[dir] = std::max(dcurv[dir], d);
            }
          }
      for (int i = 0; i < 64; ++i)
      {
        w0 = std::min(w0, oc[NC * i + 2]);
        w1 = std::max(w1, oc[NC * i + 2]);
      }
      // Along w the segments of a ray sample the data: its curvature in every direction counts.
      // Along u and v the sheets' shape alone: their data are interpolated between the
      // lattice's vertices where it holds them within SheetDataTolerance, evaluated at the
      // fragments elsewhere (DirectSheets).
      const double dall = std::max({ dcurv[0], dcurv[1], dcurv[2] });
      for (int axis = 0; axis < 3; ++axis)
      {
        const double f =
          scale * Flatness(std::sqrt(curv[axis]), axis == 2 ? dall : 0.0, w1 / w0, range);
        if (!measured[axis] && !(f <= 1.0))
          measure(axis);
        flat[axis] = measured[axis] ? std::min(screenLen[axis] * scale, f) : f;
      }
    }
    const int nu = steps(flat[0], screenLen[0]);
    const int nv = steps(flat[1], screenLen[1]);
    const bool sheetParams = settings.AdaptiveSteps && allInFront &&
      !(scale * DataSteps(dcurv[0], range, SheetDataTolerance) <= nu &&
        scale * DataSteps(dcurv[1], range, SheetDataTolerance) <= nv);
    // The sheets cut each ray into its segments: by flatness alone a flat cell would get one
    // segment per ray, so they keep a fraction of one per pixel of the w polygons (the segments
    // sample the data along the rays). Not in Physical opacity where a segment's midpoint
    // lookup is within SheetDataTolerance of its mean: every segment's data within that of the
    // range of the linear function between its ends (those at its ends are exact), and the
    // transfer function within that of linear over the cell's data (Nonlinearity: r, g, b and
    // the extinction relative to the largest). The data so: a cell whose data span at most
    // that (the convex hull of its control points holds them), or data within half of it of an
    // affine function of position (AffineSpread; linear along a straight ray) spanning no more
    // than one sheet's share of the range (SheetsPerDataRange). Physical only: a segment's
    // opacity there follows its length, which adds up along the ray, where PerLayer's follows
    // its w, which goes up and down again along a ray through a curved sheet (the sheets sample
    // it) and None's counts the segments.
    const int perRange =
      StepCount(scale * settings.SheetsPerDataRange * dataVar / range, maxSteps, allInFront);
    const double fraction = SheetFraction * screenLen[2] * scale;
    const double span = dataHi - dataLo;
    const int byFlatness = StepCount(flat[2], maxSteps, allInFront),
              byFraction = StepCount(fraction, maxSteps, allInFront);
    bool sampled = settings.AdaptiveSteps && byFraction > std::max(byFlatness, perRange);
    if (sampled && settings.Opacity == OpacityMode::Physical && range > 0.0 && span >= 0.0 &&
      tf.Nonlinearity(dataLo, dataHi) <= SheetDataTolerance)
      sampled = !(span <= SheetDataTolerance * range ||
        (settings.SheetsPerDataRange > 0.0 && span * settings.SheetsPerDataRange <= range &&
          AffineSpread(ctrl) <= SheetDataTolerance * range));
    const int nw = std::max(sampled ? byFraction : byFlatness, perRange);
    const bool tiled = nu > maxSteps || nv > maxSteps;
    const float faceDepth = FaceDepthScale(settings, frame);
    // Faces of one quad each, found at once (QuadFaces) where the sheets take one step across
    // (a cell whose sheets need more, of looser tolerances, rarely has them: not tested) and no
    // chord is NaN (a face's edge would then take the cap, EdgeSteps).
    bool quadData = false; // and their data linear (QuadFaces)
    const bool quadFaces = this->FindQuadFaces && settings.AdaptiveSteps && allInFront && nu == 1 &&
      nv == 1 && !std::isnan(chords) &&
      QuadFaces(oc, rows, tf, range, faceDepth, scale, w1 / w0, dataLo, dataHi, quadData);
    this->QuadCells += quadFaces ? 1 : 0;
    // Faces not found one quad read the chords of their rows.
    if (!quadFaces)
      for (int axis = 0; axis < 2; ++axis)
        if (!measured[axis])
          measure(axis);

    // 5. Per-pixel state of this cell over its box.
    const int bw = box.X1 - box.X0, bh = box.Y1 - box.Y0;
    const size_t area = static_cast<size_t>(bw) * bh;
    const float inf = std::numeric_limits<float>::infinity();
    // Only the face hit counts are cleared: the rest of a pixel's state is set at its first
    // face hit, and read only where there is one.
    // The arrays only grow (resizing them to each cell's box initialised what it added, 2.7%
    // of a frame).
    const float nan = std::numeric_limits<float>::quiet_NaN();
    auto atLeast = [](auto& v, size_t n)
    {
      if (v.size() < n)
        v.resize(n);
    };
    atLeast(this->Entry, area);
    atLeast(this->Exit, area);
    atLeast(this->Prev, area);
    atLeast(this->Stamp, area);
    atLeast(this->FaceHits, 4 * area);
    atLeast(this->GapStart, area);
    atLeast(this->GapEnd, area);
    atLeast(this->FaceHitCount, area);
    std::fill(this->FaceHitCount.begin(), this->FaceHitCount.begin() + area, HitCount(0));
    // The fragments' per-pixel index and arrays, captured by value: by reference they were
    // loaded again through the closures at every fragment.
    const ptrdiff_t origin = -(static_cast<ptrdiff_t>(box.Y0) * bw + box.X0);
    auto local = [origin, bw](int x, int y)
    { return static_cast<size_t>(origin + static_cast<ptrdiff_t>(y) * bw + x); };
    Hit* const entries = this->Entry.data();
    Hit* const exits = this->Exit.data();
    Hit* const prevs = this->Prev.data();
    Hit* const gapStarts = this->GapStart.data();
    Hit* const gapEnds = this->GapEnd.data();
    Hit* const faceHits = this->FaceHits.data();
    int* const stamps = this->Stamp.data();
    HitCount* const hitCounts = this->FaceHitCount.data();

    // 6. The six faces give each pixel's entry and exit. A face shared by two cells is
    // tessellated identically by both (RenderFace), so the exit of one is the entry of the
    // next; the second cell takes the first one's fragments (SharedFaces) where the opacity
    // does not need the cells' own parametric w (all modes but PerLayer).
    const bool share = settings.ShareFaces && settings.Opacity != OpacityMode::PerLayer;
    // The parametric w of the face hits serves PerLayer only: without it the rasterizer does
    // not interpolate it (the fragment is inlined there).
    auto faceFragment = [&](auto withW)
    {
      return [=](int x, int y, float d, float s, float wp)
      {
        if constexpr (!decltype(withW)::value)
          wp = 0.f;
        const size_t l = local(x, y);
        HitCount& n = hitCounts[l];
        if (n == 0)
        {
          entries[l] = exits[l] = Hit{ d, s, wp };
          prevs[l] = gapStarts[l] = Hit{ nan, 0.f, 0.f };
          stamps[l] = -1;
        }
        else if (d < entries[l].D)
          entries[l] = Hit{ d, s, wp };
        else if (d > exits[l].D)
          exits[l] = Hit{ d, s, wp };
        if (n < 4)
          faceHits[4 * l + n] = Hit{ d, s, wp };
        n = static_cast<HitCount>(std::min(n + 1, 5));
      };
    };
    for (int face = 0; face < 6; ++face)
    {
      const PixelRect* shareIn = share ? &clip : nullptr;
      const double faceRange = settings.AdaptiveSteps ? range : -1.0;
      const int n = face / 2, index = (face % 2) * 3;
      // The oriented face (n, index) is the cell's face of axis axes[n], reversed by flip[n].
      const int64_t id = faceIds && frame.Serial != 0
        ? faceIds[2 * axes[n] + ((flip[n] ? 3 - index : index) == 3 ? 1 : 0)]
        : UnknownFace;
      if (settings.Opacity == OpacityMode::PerLayer)
        this->RenderFace(frame, tf, oc, rows, n, index, scale, maxSteps, allInFront, faceRange,
          faceDepth, quadFaces, quadData, box, shareIn, id, faceFragment(std::true_type{}));
      else
        this->RenderFace(frame, tf, oc, rows, n, index, scale, maxSteps, allInFront, faceRange,
          faceDepth, quadFaces, quadData, box, shareIn, id, faceFragment(std::false_type{}));
    }
    // A cell that is not convex along a pixel's ray (the paper's torus: a quarter turn per
    // cell) has four face hits there: in, out, in again, out. The gap between the second and
    // third is outside the cell. Two hits closer than 2% of the span may be one edge hit by
    // the tessellations of both its faces: with both pairs that close (an entry and an exit,
    // each through an edge) the pixel is a plain entry and exit; with one of them (a ray
    // grazing a wall clips a corner of the cell on its way in or out) the gap stays. Where
    // the faces go by flatness they are stitched along their edges (RenderFace): an edge is
    // never hit twice, and four hits are always two passages through the cell (a ray passing
    // two of its edges clips two corners).
    const bool stitched = settings.AdaptiveSteps && allInFront;
    auto findGap = [&](size_t l)
    {
      Hit* h = &this->FaceHits[4 * l];
      std::sort(h, h + 4, [](const Hit& a, const Hit& b) { return a.D < b.D; });
      const float min = stitched ? 0.f : 0.02f * (h[3].D - h[0].D);
      if (h[2].D - h[1].D > min && (stitched || std::max(h[1].D - h[0].D, h[3].D - h[2].D) > min))
      {
        this->GapStart[l] = h[1];
        this->GapEnd[l] = h[2];
      }
    };
    // With interior sheets the gaps are needed before them; a cell of one sheet finds them
    // in the pass of its last segments (8).
    const bool sheetsWithin = nw > 1;
    if (sheetsWithin)
      for (size_t l = 0; l < area; ++l)
        if (this->FaceHitCount[l] == 4)
          findGap(l);

    // 7. The interior sheets (forward differences, or direct evaluation: DirectSheets); each
    // hit ends a segment.
    const double perLength = SegmentScale(settings);
    auto composite = [&, gapStarts, gapEnds, prevs, perLength](
                       size_t l, int x, int y, const Hit& a, const Hit& b)
    {
      const size_t pix = static_cast<size_t>(y) * frame.Width + x;
      const Hit& g0 = gapStarts[l];
      const Hit& g1 = gapEnds[l];
      if (std::isnan(g0.D) || !(b.D > g0.D) || !(a.D < g1.D))
        this->Segment(frame, pix, a, b, tf, settings, perLength, stats);
      else
      {
        if (a.D < g0.D)
          this->Segment(frame, pix, a, g0, tf, settings, perLength, stats);
        if (b.D > g1.D)
          this->Segment(frame, pix, g1, b, tf, settings, perLength, stats);
      }
      prevs[l] = b;
    };
    // The hits of sheet r at the pixels.
    auto sheetFragment = [&](int r)
    {
      // Every vertex of sheet r has the parametric w r / nw: it is not interpolated.
      const float wq = static_cast<float>(r) / nw;
      return [&, r, wq, local, hitCounts, stamps, entries, exits, prevs](
               int x, int y, float d, float s, float)
      {
        const size_t l = local(x, y);
        HitCount& faces = hitCounts[l];
        if (faces == 0)
          return; // outside the cell's faces (a sliver of the tessellation)
        if (stamps[l] == r)
        {
          ++stats.Redundant;
          return;
        }
        stamps[l] = r;
        const Hit hit{ d, s, wq };
        Hit& exit = exits[l];
        Hit& prev = prevs[l];
        if (faces == 1 || faces == OpenExit)
        {
          // One face hit only: the other lies in a sliver between two faces of this cell that
          // tessellate their shared edge differently. The sheets stand in for the missing
          // face: the nearest sheet hit in front of the face hit as the entry, or the hits
          // behind it extending the path (the last one as the exit).
          if (faces == 1 && d < exit.D)
          {
            faces = 2;
            entries[l] = prev = hit;
          }
          else if (d > exit.D)
          {
            if (std::isnan(prev.D))
              prev = entries[l];
            faces = OpenExit;
            exit = hit;
            composite(l, x, y, prev, hit);
          }
          return;
        }
        if (!(exit.D > entries[l].D))
          return; // outside the cell's faces (a sliver of the tessellation)
        if (std::isnan(prev.D))
          prev = entries[l];
        if (d > prev.D && d < exit.D)
          composite(l, x, y, prev, hit);
      };
    };
    // The forward differences' set-up (three passes over the 64 x 5 tensor) costs more than
    // evaluating the few vertices of a small lattice directly (each sheet's patch, then rows).
    const double direct = (nw - 1) * (320.0 + 80.0 * (nv + 1) + 20.0 * (nu + 1) * (nv + 1));
    const double differences = 4000.0 + 15.0 * (nw - 1) * (nu + 1) * (nv + 1);
    if (tiled || direct < differences)
      this->DirectSheets(frame, oc, nu, nv, nw, sheetParams, box, stats, sheetFragment);
    else
    {
      double fc[64 * 5];
      for (int i = 0; i < 64; ++i)
        for (int ch = 0; ch < 5; ++ch)
          fc[5 * i + ch] = oc[NC * i + ch];
      this->FD.Setup(fc, 5, nu, nv, nw);
      const size_t sheetVerts = static_cast<size_t>(nu + 1) * (nv + 1);
      this->Sheet.resize(sheetVerts * 5);
      this->Mesh.resize(sheetVerts);
      for (int r = 0; r < nw; ++r)
      {
        this->FD.NextSheet(this->Sheet.data());
        if (r == 0)
          continue; // the front face
        stats.Samples += static_cast<long long>(sheetVerts);
        const float wp = static_cast<float>(r) / nw;
        for (size_t i = 0; i < sheetVerts; ++i)
        {
          this->Project(frame, &this->Sheet[i * 5], wp, this->Mesh[i]);
          if (sheetParams)
            SetParams(this->Mesh[i], static_cast<int>(i % (nu + 1)), static_cast<int>(i / (nu + 1)),
              nu, nv);
        }
        if (sheetParams)
        {
          // The sheet's data patch: the cell's data curves along w at r / nw.
          double wb[4], derivative[4], c[16];
          CubicBasis(static_cast<double>(r) / nw, wb, derivative);
          for (int i = 0; i < 16; ++i)
            c[i] = AlongW(oc, wb, i, 4);
          CubicPatchPowers data;
          data.Set(c);
          RasterizeMesh(this->Mesh.data(), nu, nv, box, Evaluating(data, sheetFragment(r)));
        }
        else
          RasterizeMesh(this->Mesh.data(), nu, nv, box, sheetFragment(r));
      }
    }
    // 8. The last segment of every pixel: to the exit.
    for (int y = box.Y0; y < box.Y1; ++y)
      for (int x = box.X0; x < box.X1; ++x)
      {
        const size_t l = local(x, y);
        if (this->FaceHitCount[l] == 0)
          continue;
        if (!sheetsWithin && this->FaceHitCount[l] == 4)
          findGap(l);
        const Hit& exit = this->Exit[l];
        Hit prev = this->Prev[l];
        if (std::isnan(prev.D))
          prev = this->Entry[l];
        if (!(prev.D < inf))
          continue;
        if (exit.D > prev.D)
          composite(l, x, y, prev, exit);
      }
    return true;
  }

  /**
   * Bytes of scratch the renderer holds between cells, as allocated: the per-pixel state of the
   * largest cell box so far (113 bytes a pixel), the lattices and forward differences, the
   * deferred fragments and both stores of faces. A renderer kept for the next frame keeps it.
   */
  size_t MemorySize() const
  {
    return this->PixelStateBytes() + Bytes(this->Fragments) + Bytes(this->Sheet) +
      Bytes(this->Bases[0]) + Bytes(this->Bases[1]) + Bytes(this->Mesh) + Bytes(this->ZipOuter) +
      Bytes(this->ZipInner) + Bytes(this->TileStack) + this->FD.MemorySize() +
      this->Shared.MemorySize() + this->SharedById.MemorySize();
  }
  /// Frees the per-pixel state and the deferred fragments where together they hold more than
  /// maxBytes (a cell box as large as the image, a long visibility cycle), between frames.
  void Trim(size_t maxBytes)
  {
    if (this->PixelStateBytes() + Bytes(this->Fragments) <= maxBytes)
      return;
    auto drop = [](auto& v) { std::decay_t<decltype(v)>().swap(v); };
    drop(this->Entry);
    drop(this->Exit);
    drop(this->Prev);
    drop(this->FaceHits);
    drop(this->GapStart);
    drop(this->GapEnd);
    drop(this->FaceHitCount);
    drop(this->Stamp);
    drop(this->Fragments);
    this->Deferred = false;
  }

  /**
   * Deferred mode, for the cells of a visibility cycle (bvVisibility.h), which have no order
   * front to back: between BeginDeferred and FlushDeferred, RenderCell keeps each ray segment
   * as a fragment (pixel, start depth, colour, opacity) instead of compositing it, and
   * FlushDeferred composites the fragments of each pixel sorted by depth. Cells do not
   * overlap, so along a ray their segments are disjoint intervals and that order is exact.
   */
  void BeginDeferred()
  {
    this->Deferred = true;
    this->Fragments.clear();
  }
  bool IsDeferred() const { return this->Deferred; }
  void FlushDeferred(Frame& frame)
  {
    this->CompositeFragments(frame);
    this->Deferred = false;
    if (this->Fragments.capacity() > (size_t(1) << 20))
      this->Fragments.shrink_to_fit();
  }
  /// Fragments kept at most (32 bytes each; default 4 M, 128 MB): beyond, those kept are
  /// composited at once and counted (RenderStatistics::Overflows), so a cycle larger than that
  /// is only ordered exactly within each batch, and memory stays bounded.
  size_t MaxFragments = size_t(1) << 22;

  /// Sum over the 16 control-point rows along each parametric axis of (last - first): the
  /// cell's mean edge directions (times 16).
  static void EdgeSums(const glm::dvec3* pos, glm::dvec3 edge[3])
  {
    EdgeSumsOf([pos](int i) { return pos[i]; }, edge);
  }
  /// The same from the x, y, z of points of stride doubles each (RenderCell's ctrl: 4), read in
  /// place.
  static void EdgeSums(const double* pos, int stride, glm::dvec3 edge[3])
  {
    EdgeSumsOf(
      [pos, stride](int i)
      {
        const double* p = pos + static_cast<ptrdiff_t>(stride) * i;
        return glm::dvec3(p[0], p[1], p[2]);
      },
      edge);
  }
  template <typename Point>
  static void EdgeSumsOf(Point&& at, glm::dvec3 edge[3])
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      int st[3];
      AxisStrides(axis, st);
      edge[axis] = glm::dvec3(0.0);
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
        {
          const int first = j * st[1] + k * st[2];
          edge[axis] += at(first + 3 * st[0]) - at(first);
        }
    }
  }

  /**
   * The sheet axis of a cell from its 64 control points (RenderCell's ctrl, world
   * coordinates): the parametric axis most along the view ray through the cell's centre (the
   * mean control point; -z in parallel projection). away is true when that axis runs from the
   * viewer away. The mean and the edge sums are taken in world coordinates and then moved to
   * view coordinates (the map is affine): four transforms instead of 64.
   */
  static int SheetAxis(const double* ctrl, const Frame& frame, bool& away)
  {
    glm::dvec3 sum(0.0);
    for (int i = 0; i < 64; ++i)
      sum += glm::dvec3(ctrl[4 * i], ctrl[4 * i + 1], ctrl[4 * i + 2]);
    const glm::dvec3 centre(frame.WorldToView * glm::dvec4(sum / 64.0, 1.0));
    const glm::dvec3 ray =
      frame.Parallel || glm::length(centre) == 0.0 ? glm::dvec3(0, 0, -1) : glm::normalize(centre);
    glm::dvec3 edge[3];
    EdgeSums(ctrl, 4, edge);
    const glm::dmat3 linear(frame.WorldToView);
    for (int axis = 0; axis < 3; ++axis)
      edge[axis] = linear * edge[axis];
    double along[3];
    for (int axis = 0; axis < 3; ++axis)
    {
      const double len = glm::length(edge[axis]);
      along[axis] = len > 0.0 ? glm::dot(edge[axis], ray) / len : 0.0;
    }
    int w = 0;
    for (int axis = 1; axis < 3; ++axis)
      if (std::fabs(along[axis]) > std::fabs(along[w]))
        w = axis;
    away = !(along[w] < 0.0);
    return w;
  }

  /**
   * Screen bounds (pixels, clipped to rect) and smallest view depth of a cell from its control
   * points (convex hull). Returns false when a control point is not finite. A cell reaching
   * behind the near plane gets all of rect.
   */
  static bool CellBounds(
    const double* ctrl, const Frame& frame, const PixelRect& rect, PixelRect& box, double& minDepth)
  {
    double cp[64 * NC];
    bool allInFront = true;
    return Transform(ctrl, frame, rect, cp, box, minDepth, allInFront);
  }

  /**
   * Screen bounds (pixels, clipped to rect) and smallest view depth of the world-space box
   * [lo, hi], from its eight corners: a cell inside it (the box of its control points) projects
   * within them, and lies no nearer. Cheaper than CellBounds (no control points), looser by
   * the box's corners. A box reaching behind the near plane gets all of rect; one holding no
   * pixel centre of rect (NoCentre) none.
   */
  static void BoxBounds(const double lo[3], const double hi[3], const Frame& frame,
    const PixelRect& rect, PixelRect& box, double& minDepth)
  {
    minDepth = std::numeric_limits<double>::infinity();
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    bool allInFront = true;
    const Projector proj(frame);
    for (int corner = 0; corner < 8; ++corner)
    {
      double c[4];
      proj.Apply((corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1],
        (corner & 4) ? hi[2] : lo[2], c);
      minDepth = std::min(minDepth, c[3]);
      if (!(c[2] > 0.0) || c[3] < frame.NearDepth)
      {
        allInFront = false;
        continue;
      }
      double sx, sy;
      frame.Screen(c[0], c[1], c[2], sx, sy);
      x0 = std::min(x0, sx);
      x1 = std::max(x1, sx);
      y0 = std::min(y0, sy);
      y1 = std::max(y1, sy);
    }
    box = !allInFront
      ? rect
      : (NoCentre(x0, y0, x1, y1, rect) ? PixelRect{} : PixelBounds(x0, y0, x1, y1, rect));
  }

private:
  /// True when screen extent [x0, x1] x [y0, y1] holds no pixel centre of rect, with 1/256
  /// pixel to spare. In front of the near plane a cell or face lies within the screen box of
  /// its control points (the convex hull survives the projection), its scan-converted vertices
  /// within 1/512 pixel more (fixed point): where this holds, it has no fragments.
  static bool NoCentre(double x0, double y0, double x1, double y1, const PixelRect& rect)
  {
    constexpr double Spare = 1.0 / 256;
    return !(std::max(std::ceil(x0 - Spare - 0.5), static_cast<double>(rect.X0)) <=
        std::min(std::floor(x1 + Spare - 0.5), static_cast<double>(rect.X1 - 1)) &&
      std::max(std::ceil(y0 - Spare - 0.5), static_cast<double>(rect.Y0)) <=
        std::min(std::floor(y1 + Spare - 0.5), static_cast<double>(rect.Y1 - 1)));
  }

  /// The pixels covering screen extent [x0, x1] x [y0, y1] (clamped to +-1e9), within rect.
  static PixelRect PixelBounds(double x0, double y0, double x1, double y1, const PixelRect& rect)
  {
    const double big = 1e9;
    return PixelRect{ static_cast<int>(std::floor(std::max(x0, -big))),
      static_cast<int>(std::floor(std::max(y0, -big))),
      static_cast<int>(std::ceil(std::min(x1, big))) + 1,
      static_cast<int>(std::ceil(std::min(y1, big))) + 1 }
      .Intersect(rect);
  }

  /**
   * World to clip x, y, w and view depth (-z) in one affine map (Frame::WorldToClip's rows x,
   * y, w and WorldToView's row z), its coefficients copied out of the frame so that the
   * compiler keeps them in registers while the results are stored.
   */
  struct Projector
  {
    double M[4][4]; // output row r = M[r][0] x + M[r][1] y + M[r][2] z + M[r][3]
    explicit Projector(const Frame& frame)
    {
      for (int c = 0; c < 4; ++c)
      {
        this->M[0][c] = frame.WorldToClip[c][0];
        this->M[1][c] = frame.WorldToClip[c][1];
        this->M[2][c] = frame.WorldToClip[c][3];
        this->M[3][c] = -frame.WorldToView[c][2];
      }
    }
    void Apply(double x, double y, double z, double out[4]) const
    {
      for (int r = 0; r < 4; ++r)
        out[r] = this->M[r][0] * x + this->M[r][1] * y + this->M[r][2] * z + this->M[r][3];
    }
  };

  static bool Transform(const double* ctrl, const Frame& frame, const PixelRect& clip, double* cp,
    PixelRect& box, double& minDepth, bool& allInFront)
  {
    allInFront = true;
    minDepth = std::numeric_limits<double>::infinity();
    const Projector proj(frame);
    const double nearDepth = frame.NearDepth;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    // Zero while every point is finite: x * 0 is NaN for an infinite or NaN x, and a point's
    // clip x sums its coordinates times finite coefficients (0 x inf is NaN too). Only where
    // it is not are the points tested one by one (a product overflowing, a NaN camera).
    double notFinite = 0.0;
    // First the map alone (fewer values live at once: its coefficients stay in registers),
    // then the screen positions and bounds from the stored points.
    for (int i = 0; i < 64; ++i)
    {
      const double* p = ctrl + 4 * i;
      double* o = cp + NC * i;
      proj.Apply(p[0], p[1], p[2], o);
      o[4] = p[3];
      o[5] = 0.0; // set after orientation
    }
    for (int i = 0; i < 64; ++i)
    {
      double* o = cp + NC * i;
      const double c[4] = { o[0], o[1], o[2], o[3] };
      notFinite += c[0] * 0.0 + o[4] * 0.0;
      const bool front = c[2] > 0.0;
      double sx = 0.0, sy = 0.0;
      if (front)
        frame.Screen(c[0], c[1], c[2], sx, sy);
      o[6] = sx;
      o[7] = sy;
      x0 = std::min(x0, sx);
      x1 = std::max(x1, sx);
      y0 = std::min(y0, sy);
      y1 = std::max(y1, sy);
      minDepth = std::min(minDepth, c[3]);
      if (!front || c[3] < nearDepth)
        allInFront = false;
    }
    // A non-finite camera matrix gives the same: the inputs decide.
    if (notFinite != 0.0)
      for (int i = 0; i < 64; ++i)
      {
        const double* p = ctrl + 4 * i;
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) &&
              std::isfinite(p[3])))
          return false;
      }
    // A cell holding no pixel centre has nothing to composite (an empty box: culled).
    box = !allInFront                  ? clip
      : NoCentre(x0, y0, x1, y1, clip) ? PixelRect{}
                                       : PixelBounds(x0, y0, x1, y1, clip);
    return true;
  }

  struct Hit
  {
    float D, S, W; // view depth, data value, parametric w
  };

  /// True when no pixel of box can take anything from a cell starting at minDepth.
  static bool Covered(const Frame& frame, const PixelRect& box, double minDepth)
  {
    for (int y = box.Y0; y < box.Y1; ++y)
      for (int x = box.X0; x < box.X1; ++x)
      {
        const size_t pix = static_cast<size_t>(y) * frame.Width + x;
        if (!frame.Color[pix].Saturated() && minDepth < frame.OpaqueDepth[pix])
          return false;
      }
    return true;
  }

  /**
   * Cubic Bernstein weights at t = i / n, i = i0..i1: out[4 (i - i0) + k]. Those past the middle
   * are the mirror images of those before it (B_k(1 - t) = B_(3-k)(t)) bit for bit, so that a
   * curve evaluated with them in one direction or the other gives the same points (FaceTile).
   */
  static void Basis(int n, int i0, int i1, std::vector<double>& out)
  {
    out.resize(4 * static_cast<size_t>(i1 - i0 + 1));
    double b[4], derivative[4];
    for (int i = i0; i <= i1; ++i)
    {
      double* o = &out[4 * static_cast<size_t>(i - i0)];
      if (2 * i <= n)
        CubicBasis(static_cast<double>(i) / n, o, derivative);
      else
      {
        CubicBasis(static_cast<double>(n - i) / n, b, derivative);
        for (int k = 0; k < 4; ++k)
          o[k] = b[3 - k];
      }
    }
  }

  /// Lattice steps along a direction at most, for a cell that covers all of the image.
  static constexpr int MaxLatticeSteps = 1 << 15;
  /// Steps per direction of a tile of a cell larger than the image.
  static constexpr int TileSteps = 16;

  /**
   * The cap on the steps along a direction of projected length len (pixels) in an image of
   * diagonal diag: maxSteps for what fits in the image, proportionally more beyond (at most
   * MaxLatticeSteps), so that the part within the image keeps up to maxSteps.
   */
  static int StepCap(double len, double diag, int maxSteps)
  {
    if (!(len > diag) || !(diag > 0.0))
      return maxSteps;
    const double cap = std::ceil(maxSteps * (len / diag));
    return cap < MaxLatticeSteps ? std::max(static_cast<int>(cap), maxSteps)
                                 : std::max(MaxLatticeSteps, maxSteps);
  }

  /// Bezier control points of the piece [t0, t1] of the cubic p, by two de Casteljau splits.
  static void CubicPiece(const double p[4], double t0, double t1, double out[4])
  {
    double lower[4], upper[4];
    SplitCubic(p, t1, lower, upper); // [0, t1]
    if (t0 > 0.0 && t1 > 0.0)
      SplitCubic(lower, t0 / t1, upper, out); // its [t0 / t1, 1]
    else
      std::copy(lower, lower + 4, out);
  }

  /**
   * False when no pixel centre of box can be covered by a bicubic patch of 16 control
   * points (clip x, y, w) in front of the viewer: their screen hull lies outside box, by a
   * pixel's margin against rounding. True whenever a point is not in front.
   */
  static bool PieceMayCover(const Frame& frame, const double (*pts)[3], const PixelRect& box)
  {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (int i = 0; i < 16; ++i)
    {
      if (!(pts[i][2] > 0.0))
        return true;
      double sx, sy;
      frame.Screen(pts[i][0], pts[i][1], pts[i][2], sx, sy);
      x0 = std::min(x0, sx);
      x1 = std::max(x1, sx);
      y0 = std::min(y0, sy);
      y1 = std::max(y1, sy);
    }
    return x1 >= box.X0 - 1.0 && x0 <= box.X1 + 1.0 && y1 >= box.Y0 - 1.0 && y0 <= box.Y1 + 1.0;
  }

  /// A piece of a patch's lattice: vertices [I0, I1] x [J0, J1].
  struct Tile
  {
    int I0, I1, J0, J1;
  };
  std::vector<Tile> TileStack;
  std::vector<RasterVertex> ZipOuter, ZipInner;

  /// Screen distance in pixels between two control points (screen x, y in channels 6-7).
  static double ScreenDistance(const double* a, const double* b)
  {
    const double dx = b[6] - a[6], dy = b[7] - a[7];
    return std::sqrt(dx * dx + dy * dy); // not std::hypot: a libm call, 7% of a small cell
  }

  /// Steps for n (a projected length times the step scale): at least 1, at most maxSteps, and
  /// maxSteps for a cell reaching behind the near plane (its projection is unbounded).
  static int StepCount(double n, int maxSteps, bool allInFront)
  {
    if (!allInFront || !(n < maxSteps))
      return maxSteps;
    return std::max(static_cast<int>(std::ceil(n)), 1);
  }

  /// Chords of a cubic stay within this many pixels of its projection, and ...
  static constexpr double PixelTolerance = 0.2;
  /// The faces' chords (RenderFace) stay within this many pixels: a face seen edge-on is the
  /// silhouette of its cell, and rays grazing it have long paths (measured at 512^2 against
  /// the reference, Step Scale 1, torus / blunt fin tricubic: 0.2 px 62.4 / 69.7 dB, 0.05 px
  /// 67.3 / 71.0 dB, 0.02 px 68.7 / 71.6 dB; one step per pixel 69.4 / 72.1 dB; the blunt fin's
  /// frame costs 5.81 / 5.87 / 6.07 G instructions, 6.8 G at one step per pixel).
  static constexpr double FacePixelTolerance = 0.05;
  /// The faces' lattices follow their shape alone (FaceFlatness has no data term). A face
  /// whose lattice keeps the chords of its data within this fraction of the transfer
  /// function's range interpolates its data between its vertices; the others evaluate their
  /// data patch at each fragment's parameters (RenderFace). (Before, the data term refined the
  /// lattice to this tolerance: it decided 80% of the combustor's face directions. Without it
  /// the combustor's frame is 14% shorter, the warped 32^3 grid's 1% longer (the depth term's
  /// extinction found more often); against the reference at 512^2 the combustor 62.1 -> 62.7
  /// dB, the blunt fin 67.7 -> 68.1 dB, the LOx post the same bits, the accuracy test's torus
  /// and warped grid within 0.1 dB, the robustness test's twisted ring 53.2 / 42.2 -> 53.0 /
  /// 41.8 dB.)
  static constexpr double FaceDataTolerance = 1.0 / 1024.0;
  /// The sheets' count along w keeps the data within this fraction of the transfer function's
  /// range along the rays (a segment's data error shifts its colour and opacity), and a cell
  /// whose u, v lattice does not hold its sheets' data within it evaluates them at each
  /// fragment (DirectSheets; until 2ab0791 the data refined the u, v lattice). Measured at 512^2
  /// against the reference, Step Scale 1, from 1/2048: torus / warped 16^3 / blunt fin / combustor
  /// Tricubic 67.3 / 64.6 / 71.0 / 64.7 -> 66.3 / 63.1 / 69.1 / 63.5 dB, largest errors the same;
  /// one steady frame -8% / -25% instructions on the blunt fin / combustor (1/512 for the faces too
  /// cost the robustness test's twisted ring 51.4 -> 47.6 dB; u and v at 1/2048 kept half the
  /// gain). Then 1/512 -> 1/256 (one 8-bit level of the range), with SheetFraction 0.35 ->
  /// 0.25: 66.9 / 62.9 / 68.9 / 63.2 -> 64.9 / 62.3 / 67.7 / 62.1 dB, largest errors the same; one
  /// steady frame -10% on the combustor (1/256 alone), -13% / -9% / -4% / -10% on the combustor /
  /// blunt fin / LOx post / warped 32^3 (both).
  static constexpr double SheetDataTolerance = 1.0 / 256.0;
  /// ... and a step's clip w varies by at most this fraction (screen-linear interpolation).
  static constexpr double PerspectiveTolerance = 0.05;
  /// The faces' chords (and their edges') keep the optical depth of the ray's segment next to
  /// them within this much of the surface's (Physical; FaceDepthScale, FaceFlatness): a face
  /// bulging towards the viewer with a flat projection and flat data is otherwise one quad, its
  /// entry depth off by the sag (1/1024 failed the slab test in one pixel, a face seen edge-on).
  static constexpr double DepthTolerance = 1.0 / 2048.0;
  /// The data of a ray's segment next to a face lie within this fraction of the range beyond
  /// the face's own (DataExtinction).
  static constexpr double ExtinctionMargin = 1.0 / 32.0;
  /// Sheets at least this fraction of one per pixel of the w control polygons: the rays'
  /// segments sample the data along them (measured at 512^2 against the reference, Step Scale 1:
  /// none 64.0 / 71.4 dB on the torus / blunt fin tricubic, 0.35 69.4 / 72.1 dB, one per pixel
  /// 76.5 / 74.4 dB with 2.5 / 1.5 times the segments, before the sheets went to data within
  /// SheetDataTolerance; 0.35 -> 0.25 with it at 1/256 above: the blunt fin's frame -7% alone).
  /// Not in Physical opacity where every segment's data are within SheetDataTolerance of linear
  /// and the table within it of linear over the cell's data (RenderCell): cells whose data span
  /// at most that (7% / 13% fewer segments on the blunt fin / LOx post, 2% / 3% shorter
  /// frames), or data that close to affine in position (AffineSpread: warped 32^3 grid 17% fewer
  /// segments, -8%; combustor -3% / -1.5%; blunt fin -1%); against the reference at 512^2
  /// within 0.1 dB (warped 32^3 65.4 -> 65.5 dB).
  static constexpr double SheetFraction = 0.25;

  /**
   * Steps along a direction that keep its chords within tolerance of the curves, from the
   * largest second difference of its control rows in screen pixels (curv) and in data
   * (dcurv): Wang's bound for cubics, n >= sqrt(3/4 M / tolerance) (the chord of a step h
   * deviates at most h^2 max|f''| / 8 and |f''| <= 6 M); wRatio is the largest over the
   * smallest clip w of the control points (perspective); pixels and dataTolerance are the
   * chords' tolerances in pixels and as a fraction of the range.
   */
  static double Flatness(double curv, double dcurv, double wRatio, double range,
    double pixels = PixelTolerance, double dataTolerance = SheetDataTolerance)
  {
    const double geometry = std::sqrt(0.75 * curv / pixels);
    const double data = range > 0.0 ? std::sqrt(0.75 * dcurv / (dataTolerance * range)) : 0.0;
    const double perspective = (wRatio - 1.0) / PerspectiveTolerance;
    return std::max({ geometry, data, perspective });
  }

  /// Steps along a direction that keep the chords of its data within tolerance of the range
  /// (Flatness's data term), from the largest second difference dcurv.
  static double DataSteps(double dcurv, double range, double tolerance)
  {
    return range > 0.0 ? std::sqrt(0.75 * dcurv / (tolerance * range)) : 0.0;
  }

  /**
   * The faces' view-depth tolerance per unit of extinction: an error e in the depth of a face
   * changes the length of the ray's segment next to it by at most e x the frame's largest ray
   * factor, and its optical depth by that x its extinction / the unit distance (Physical), kept
   * within DepthTolerance. 0 (no depth term) in the other modes, where the opacity of a segment
   * does not depend on its length. A float, the same bits in both cells of a face
   * (FaceContext).
   */
  static float FaceDepthScale(const RenderSettings& settings, const Frame& frame)
  {
    if (settings.Opacity != OpacityMode::Physical || !(settings.UnitDistance > 0.0))
      return 0.f;
    const double scale = DepthTolerance * settings.UnitDistance / frame.MaxRayFactor;
    if (!(scale > 0.0))
      return 0.f;
    // Within float's range: a tiny unit distance keeps the term (the tightest tolerance).
    return static_cast<float>(
      std::min(std::max(scale, static_cast<double>(std::numeric_limits<float>::denorm_min())),
        static_cast<double>(std::numeric_limits<float>::max())));
  }

  /**
   * The steps of a face's direction (Flatness by its shape alone: the data are evaluated at
   * the fragments, RenderFace) that also keep its chords within the view-depth
   * tolerance of the surface (ddepth: the largest second difference, and 3 x twist, of its
   * control points' view depth): depthScale (FaceDepthScale, 0 for none) over the extinction
   * of the ray's segments next to the face. That is at most the table's largest (kmax); only
   * where the depth term binds with it is the face's own computed, extinction(): the largest
   * over the data of its control points widened by ExtinctionMargin of the range (the
   * segment next to a face has its mean data there, the sheets' data steps at the default
   * SheetsPerDataRange).
   */
  template <typename Extinction>
  static double FaceFlatness(double curv, double ddepth, double wRatio, double range,
    float depthScale, double kmax, Extinction&& extinction)
  {
    const double f = Flatness(curv, 0.0, wRatio, range, FacePixelTolerance);
    if (!(depthScale > 0.f) || !(ddepth > 0.0))
      return f;
    const double perExtinction = 0.75 * ddepth / depthScale; // squared steps per extinction
    if (perExtinction * kmax <= f * f)
      return f;
    return std::max(f, std::sqrt(perExtinction * extinction()));
  }

  /// The largest extinction of data [lo, hi] widened by ExtinctionMargin of range.
  static double DataExtinction(const TransferFunctionTable& tf, double lo, double hi, double range)
  {
    const double margin = ExtinctionMargin * range;
    return tf.MaxExtinction(lo - margin, hi + margin);
  }

  /// Raises ddepth to the second difference a - 2 b + c of the view depth (channel 3), summed
  /// as SecondDifference does.
  static void DepthDifference(const double* a, const double* b, const double* c, double& ddepth)
  {
    ddepth = std::max(ddepth, std::fabs((a[3] + c[3]) - 2.0 * b[3]));
  }

  /// Raises curv2 (squared, screen pixels) and dcurv (data) to the second difference
  /// a - 2 b + c.
  static void SecondDifference(
    const double* a, const double* b, const double* c, double& curv2, double& dcurv)
  {
    // (a + c) - 2 b: the same bits for c, b, a (an edge's counts must not depend on its
    // direction, EdgeSteps).
    const double x = (a[6] + c[6]) - 2.0 * b[6], y = (a[7] + c[7]) - 2.0 * b[7];
    curv2 = std::max(curv2, x * x + y * y);
    dcurv = std::max(dcurv, std::fabs((a[4] + c[4]) - 2.0 * b[4]));
  }

  /// 3 x the twists of the net's quad p00, p10, p01, p11 (the mixed derivative of a bicubic is
  /// 9 x its twists, its chords' error 1/4 of that per unit step in both directions, against
  /// 3/4 M along one): in screen pixels (t2, squared), data (d) and view depth (depth). Summed
  /// as (p00 + p11) - (p10 + p01), whose magnitude is the same bits in all 8 orientations of
  /// the quad: a face's canonical net (RenderFace) and its cell's net give the same values.
  static void TwistTerms(const double* p00, const double* p10, const double* p01, const double* p11,
    double& t2, double& d, double& depth)
  {
    auto twist = [=](int ch) { return (p00[ch] + p11[ch]) - (p10[ch] + p01[ch]); };
    const double x = twist(6), y = twist(7);
    t2 = 9.0 * (x * x + y * y);
    d = 3.0 * std::fabs(twist(4));
    depth = 3.0 * std::fabs(twist(3));
  }

  /**
   * What RenderCell measured of the oriented solid's control rows for its step counts, kept for
   * its faces, whose rows they are: the rows along axis a indexed by their point of index 0
   * along a (16 of the 64 entries per axis used). Chord: the screen distances of the row's
   * three control polygon legs (in front of the near plane); Curv and DataCurv: the largest
   * squared second difference in screen pixels and in data (SecondDifference; with adaptive
   * steps in front of the near plane, the only case in which a face uses them). A leg's length
   * and a row's second differences are the same bits in either direction, and a face sums the
   * legs symmetrically, so its counts do not depend on which cell measured the row.
   */
  struct ControlRows
  {
    double Chord[3][64][3];
    double Curv[3][64];
    double DataCurv[3][64];
  };

  /**
   * True when RenderFace would find every face of the oriented solid oc one quad, flat and in
   * front of the near plane (range >= 0): one step in both directions and along each edge.
   * What a face's and an edge's counts grow with (FaceFlatness, growing with each argument),
   * taken here over all six faces, bounds theirs: the largest second differences of the faces'
   * rows in screen pixels (ControlRows) and view depth (DepthDifference, symmetric),
   * the largest twist terms of the faces' nets (TwistTerms, the same bits in a face's canonical
   * net), the clip w ratio of all 64 points (wRatio) and the extinction of all their data (dataLo,
   * dataHi: the range of the 64 points' data). Each value is the face's own arithmetic (values that
   * are not numbers dropped alike by the maxima), so the faces skip their analysis with the same
   * result; a face between two cells is the same quad from either. On the warped 64^3 grid at
   * 512^2, 97% of the cells. False says nothing (the faces then take their own counts): a test of
   * part of the maxima may end it. Where true, linearData tells whether the data of every face are
   * within FaceDataTolerance at one step (the maxima of its rows' and twists' data terms over the
   * six faces, which bound each face's own: RenderFace then interpolates them between the corners
   * without its own test).
   */
  static bool QuadFaces(const double* oc, const ControlRows& rows, const TransferFunctionTable& tf,
    double range, float depth, double scale, double wRatio, double dataLo, double dataHi,
    bool& linearData)
  {
    linearData = false;
    if (!(range >= 0.0))
      return false;
    // FaceFlatness grows with each argument (and is at least Flatness): the maxima over a part
    // already too large end the test, the edges' first, then all the faces' rows', then the
    // twists'.
    double curv = 0.0, dcurv = 0.0, ddepth = 0.0, ext = -1.0;
    auto extinction = [&]()
    {
      if (ext < 0.0)
        ext = DataExtinction(tf, dataLo, dataHi, range);
      return ext;
    };
    auto flat = [&]()
    {
      return scale *
        FaceFlatness(
          std::sqrt(curv), ddepth, wRatio, range, depth, tf.GetMaxExtinction(), extinction) <=
        1.0;
    };
    // First the cell's 12 edges, screen only (no extinction): most cells that are not all quads
    // end there.
    for (int axis = 0; axis < 3; ++axis)
    {
      int st[3];
      AxisStrides(axis, st);
      for (int j = 0; j < 4; j += 3)
        for (int k = 0; k < 4; k += 3)
        {
          const int first = j * st[1] + k * st[2];
          curv = std::max(curv, rows.Curv[axis][first]);
        }
    }
    if (!(scale * Flatness(std::sqrt(curv), 0.0, wRatio, range, FacePixelTolerance) <= 1.0))
      return false;
    for (int axis = 0; axis < 3; ++axis)
    {
      int st[3];
      AxisStrides(axis, st);
      const int step = NC * st[0];
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
          if (!((j == 1 || j == 2) && (k == 1 || k == 2))) // not an interior row, on no face
          {
            const int first = j * st[1] + k * st[2];
            const double* a = oc + NC * first;
            double rowDdepth = 0.0;
            DepthDifference(a, a + step, a + 2 * step, rowDdepth);
            DepthDifference(a + step, a + 2 * step, a + 3 * step, rowDdepth);
            curv = std::max(curv, rows.Curv[axis][first]);
            dcurv = std::max(dcurv, rows.DataCurv[axis][first]);
            ddepth = std::max(ddepth, rowDdepth);
          }
    }
    if (!flat())
      return false;
    const int stride[3] = { 1, 4, 16 };
    for (int n = 0; n < 3; ++n)
    {
      const int sa = stride[n == 0 ? 1 : 0], sb = stride[n == 2 ? 1 : 2];
      for (int index = 0; index < 4; index += 3)
        for (int b = 0; b < 3; ++b)
          for (int a = 0; a < 3; ++a)
          {
            const double* p00 = oc + NC * (index * stride[n] + a * sa + b * sb);
            double t2, d, t;
            TwistTerms(p00, p00 + NC * sa, p00 + NC * sb, p00 + NC * (sa + sb), t2, d, t);
            curv = std::max(curv, t2);
            dcurv = std::max(dcurv, d);
            ddepth = std::max(ddepth, t);
          }
    }
    if (!flat())
      return false;
    linearData = scale * DataSteps(dcurv, range, FaceDataTolerance) <= 1.0;
    return true;
  }

  /**
   * Tessellates face (axis, index 0 or 3) of the oriented solid oc and scan-converts it within
   * box. The face's 16 control points are first put into a canonical order (of the 8
   * symmetries of the 4 x 4 net, the one whose first corner is lexicographically smallest in
   * clip space, then whose second corner precedes its third), and the step counts come from
   * the face alone: two cells sharing the face, whatever their orientation, produce the same
   * vertices and triangles bit for bit. Without flatness (range < 0, or a cell reaching behind
   * the near plane) the lattice has one step per pixel of the face's control polygons, and two
   * faces of a cell meeting at an edge may tessellate it differently (a sliver between their
   * chords, rays through which miss an entry or an exit; at one step per pixel it is far below
   * a pixel). With flatness the lattice takes fewer steps where the face is flat (its rows'
   * second differences and twists in screen position and view depth: FaceFlatness; depth,
   * FaceDepthScale, 0 for no depth term), and each edge its own count from its
   * four control points alone, with what the whole frame shares (EdgeSteps): the edge's vertices
   * are then the same bit for bit in every face meeting there, in this cell and its neighbours, and
   * strips stitch them to the lattice's inner vertices (ZipEdge), so the cell's faces are
   * watertight. (Tried and dropped: lattices by flatness from each face alone leave a cell's edges
   * disagreeing, 2 pixels in 3364 of the slab tests off their closed form by up to 20% at 0.02
   * pixels of chord error; counts per cell along each axis make a cell's edges agree but not a face
   * shared by two cells, and a face seen edge-on turns any difference of its two tessellations into
   * a large one in depth: 45 pixels in 3364 off by up to 8%.) A face whose edges take its
   * lattice's own steps is that lattice alone, not stitched (its boundary vertices are the
   * edges'), a flat face whose edges are single chords one quad. The data do not refine the
   * lattice: where it holds them within FaceDataTolerance they are interpolated between the
   * vertices, elsewhere the vertices carry their parameters on the canonical net (SetParams)
   * instead and each fragment's data is the face's patch (CubicPatchPowers) at its interpolated
   * parameters; the choice and the values from the face alone, the same bits from either cell. A
   * lattice of more than TileSteps steps along a direction (in front of the near plane) is
   * tessellated in tiles, and tiles whose
   * piece of the face lies outside box (by its control points' convex hull) are skipped.
   * The lengths and second differences of the face's rows are the cell's (rows: ControlRows).
   */
  template <typename Fragment>
  void RenderFace(const Frame& frame, const TransferFunctionTable& tf, const double* oc,
    const ControlRows& rows, int axis, int index, double scale, int maxSteps, bool allInFront,
    double range, float depth, bool quad, bool quadData, const PixelRect& box,
    const PixelRect* shareIn, int64_t faceId, Fragment&& fragment)
  {
    // A face its cell found one quad (quad, flatness), kept by id or not kept, is its four
    // corners' quad (FaceTile): of its net it needs the corners only. A face kept by its net
    // needs the whole net.
    const bool byId = shareIn && faceId >= 0;
    bool byNet = shareIn && faceId == UnknownFace;
    const bool flatness = range >= 0.0 && allInFront;
    const bool cornersOnly = flatness && quad && !byNet;
    // Face net f(a, b), a, b in 0..3, as indices into oc (the corners alone where they do).
    const int stride[3] = { 1, 4, 16 };
    const int base = index * stride[axis], strideA = stride[axis == 0 ? 1 : 0],
              strideB = stride[axis == 2 ? 1 : 2];
    int net[16];
    auto netPoint = [&](int i) { net[i] = base + (i % 4) * strideA + (i / 4) * strideB; };
    ForNet(cornersOnly, netPoint);
    // A face its cells named (faceId >= 0) is kept whatever its size and found by its id,
    // before anything of it is computed (SharedById); a face with no second cell is not kept.
    FaceIdKey idKey;
    if (byId)
    {
      idKey.Set(faceId, allInFront, maxSteps, range, depth, scale, *shareIn, frame);
      if (GiveBack(this->SharedById, this->SharedById.Find(idKey), box, fragment))
        return;
    }
    // A face whose control points' screen box holds no pixel centre of box (NoCentre) has no
    // fragments: it is not computed (nor kept: its neighbour, whose box holds the same centres
    // of the face's box, skips it alike, so none is found above). Edge-on faces of thin cells:
    // 48% of the LOx post's faces, 21% of the blunt fin's. The range of clip w too, for the
    // flatness below (the same 16 points). A face of one quad lies within its corners' box (its
    // two triangles' vertices, within 1/512 pixel): a neighbour that computes the face anyway
    // (not all quads) keeps it for nobody, and gives its own pixels the same triangles.
    double fx0 = 1e300, fx1 = -1e300, fy0 = 1e300, fy1 = -1e300;
    double w0 = std::numeric_limits<double>::infinity(), w1 = 0.0;
    if (allInFront)
    {
      auto extend = [&](int i)
      {
        const double* p = oc + NC * net[i];
        fx0 = std::min(fx0, p[6]);
        fx1 = std::max(fx1, p[6]);
        fy0 = std::min(fy0, p[7]);
        fy1 = std::max(fy1, p[7]);
        w0 = std::min(w0, p[2]);
        w1 = std::max(w1, p[2]);
      };
      ForNet(cornersOnly, extend);
      if (NoCentre(fx0, fy0, fx1, fy1, box))
      {
        ++this->EmptyFaces;
        return;
      }
    }
    auto less = [oc](int p, int q)
    {
      for (int ch = 0; ch < 4; ++ch)
      {
        const double x = oc[NC * p + ch], y = oc[NC * q + ch];
        if (x != y)
          return x < y;
      }
      return false;
    };
    // The 8 symmetries: optional transpose, then flips of a and b. The choice looks at three
    // corners only (cand[0], cand[3], cand[12]), so those are mapped first and the whole net
    // once, for the symmetry chosen.
    auto mapped = [&net](int sym, int a, int b) { return net[FaceSymmetry.At[sym][a + 4 * b]]; };
    int bestSym = 0;
    int b0 = mapped(0, 0, 0), b3 = mapped(0, 3, 0), b12 = mapped(0, 0, 3);
    for (int sym = 1; sym < 8; ++sym)
    {
      const int c0 = mapped(sym, 0, 0), c3 = mapped(sym, 3, 0), c12 = mapped(sym, 0, 3);
      bool better = false;
      if (less(c0, b0))
        better = true;
      else if (!less(b0, c0))
        better = less(c3, c12) && !less(b3, b12);
      if (better)
      {
        bestSym = sym;
        b0 = c0;
        b3 = c3;
        b12 = c12;
      }
    }
    // The canonical net: its points' indices into oc, and their channels (the corners' alone
    // where they do: the symmetries map corners to corners).
    int best[16];
    double cnet[16][NF];
    auto canonicalPoint = [&](int i) { best[i] = net[FaceSymmetry.At[bestSym][i]]; };
    auto canonical = [&](int i)
    {
      canonicalPoint(i);
      for (int ch = 0; ch < NF; ++ch)
        cnet[i][ch] = oc[NC * best[i] + ch];
    };
    ForNet(cornersOnly, canonical);
    // The indices of the whole net where only its corners were taken (their channels stay
    // unread), once.
    bool whole = !cornersOnly;
    auto wholeNet = [&]()
    {
      if (whole)
        return;
      whole = true;
      for (int i = 0; i < 16; ++i)
        netPoint(i);
      for (int i = 0; i < 16; ++i)
        canonicalPoint(i);
    };
    // The rows of the canonical net along each direction (j = 0..3; the edges are j = 0, 3)
    // as indices into oc with the axis and first point of the cell's row (ControlRows), and
    // the twist terms of its 9 quads (TwistTerms).
    auto forRows = [&](auto&& f)
    {
      for (int dir = 0; dir < 2; ++dir)
        for (int j = 0; j < 4; ++j)
        {
          int q[4];
          for (int i = 0; i < 4; ++i)
            q[i] = best[dir == 0 ? i + 4 * j : j + 4 * i];
          const int step = std::abs(q[1] - q[0]);
          f(dir, j, q, step == 1 ? 0 : (step == 4 ? 1 : 2), std::min(q[0], q[3]));
        }
    };
    auto forTwists = [&](auto&& f)
    {
      for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a)
        {
          double t2, d, t;
          TwistTerms(oc + NC * best[a + 4 * b], oc + NC * best[a + 1 + 4 * b],
            oc + NC * best[a + 4 * b + 4], oc + NC * best[a + 5 + 4 * b], t2, d, t);
          f(t2, d, t);
        }
    };
    // The neighbour may have kept this face: its key is the canonical net and what decides the
    // step counts, so they are only computed for a face not found.
    SharedFaces::Key key;
    // A face of a few pixels costs less to compute again than to keep: by the screen box of
    // its control points (the same bits in both cells), in front of the near plane.
    const bool early =
      byNet && (!allInFront || (fx1 - fx0) * (fy1 - fy0) >= SharedFaces::MinPixels);
    auto shared = [&]()
    {
      key.Set(cnet, allInFront, maxSteps, range, depth, scale, *shareIn, frame);
      return GiveBack(this->Shared, this->Shared.Find(key), box, fragment);
    };
    if (early && shared())
      return;
    // Step counts from the face's own control polygons (one step per pixel), or fewer where
    // it is flat (range >= 0, in front of the viewer): then its edges take their own counts
    // (EdgeSteps) and are stitched to the lattice's inner vertices (ZipEdge).
    bool zipped = flatness;
    int edgeSteps[4] = { 1, 1, 1, 1 }; // the rows j = 0, 3 of each direction are the edges
    int fn[2] = { 1, 1 };
    // The largest second differences of the face's data along each direction (its rows' and
    // twists', as in Flatness), for the choice between interpolating them and evaluating them.
    double dcurv[2] = { 0, 0 };
    if (flatness && quad)
    {
      zipped = false; // one quad, as the analysis below finds (QuadFaces)
      if (!quadData)
      {
        wholeNet();
        forRows([&](int dir, int, const int*, int rowAxis, int first)
          { dcurv[dir] = std::max(dcurv[dir], rows.DataCurv[rowAxis][first]); });
        forTwists(
          [&](double, double d, double)
          {
            for (double& c : dcurv)
              c = std::max(c, d);
          });
      }
    }
    else
    {
      const double diag = frame.Diagonal();
      double len[2] = { 0, 0 }, curv[2] = { 0, 0 }, ddepth[2] = { 0, 0 };
      if (allInFront)
        forRows(
          [&](int dir, int j, const int* q, int rowAxis, int first)
          {
            const double* pts[4];
            for (int i = 0; i < 4; ++i)
              pts[i] = oc + NC * q[i];
            // The cell's measures of this row (ControlRows), summed symmetrically: the same bits
            // whichever way the face runs along it (and EdgeSteps sums its legs so too).
            const double* d = rows.Chord[rowAxis][first];
            len[dir] = std::max(len[dir], (d[0] + d[2]) + d[1]);
            if (!flatness)
              return;
            const double rowCurv = rows.Curv[rowAxis][first];
            double rowDdepth = 0.0;
            DepthDifference(pts[0], pts[1], pts[2], rowDdepth);
            DepthDifference(pts[1], pts[2], pts[3], rowDdepth);
            curv[dir] = std::max(curv[dir], rowCurv);
            dcurv[dir] = std::max(dcurv[dir], rows.DataCurv[rowAxis][first]);
            ddepth[dir] = std::max(ddepth[dir], rowDdepth);
            if (j == 0 || j == 3)
              edgeSteps[2 * dir + (j == 3 ? 1 : 0)] =
                EdgeSteps(pts, d, rowCurv, rowDdepth, scale, diag, maxSteps, range, tf, depth);
          });
      for (int dir = 0; dir < 2; ++dir)
        fn[dir] = StepCount(
          len[dir] * scale, allInFront ? StepCap(len[dir], diag, maxSteps) : maxSteps, allInFront);
      if (flatness)
      {
        double faceExtinction = -1.0; // computed where the depth term needs it
        auto extinction = [&]()
        {
          if (faceExtinction < 0.0)
          {
            double s0 = std::numeric_limits<double>::infinity(), s1 = -s0;
            for (int i = 0; i < 16; ++i)
            {
              s0 = std::min(s0, oc[NC * best[i] + 4]);
              s1 = std::max(s1, oc[NC * best[i] + 4]);
            }
            faceExtinction = DataExtinction(tf, s0, s1, range);
          }
          return faceExtinction;
        };
        forTwists(
          [&](double t2, double d, double t)
          {
            for (int dir = 0; dir < 2; ++dir)
            {
              curv[dir] = std::max(curv[dir], t2);
              dcurv[dir] = std::max(dcurv[dir], d);
              ddepth[dir] = std::max(ddepth[dir], t);
            }
          });
        for (int dir = 0; dir < 2; ++dir)
          fn[dir] = std::min(fn[dir],
            StepCount(scale *
                FaceFlatness(std::sqrt(curv[dir]), ddepth[dir], w1 / w0, range, depth,
                  tf.GetMaxExtinction(), extinction),
              StepCap(len[dir], diag, maxSteps), true));
        // A face whose edges take the lattice's own steps (both edges of each direction) is its
        // lattice alone: its boundary vertices are the edges' points bit for bit (FaceTile's
        // rows at the end weights 1, 0, 0, 0 are the net's, LatticeRow and RowPoint sum as
        // ZipEdge's edges do), a flat face whose edges are single chords one quad between its
        // corners. Otherwise at least 2 steps, for the lattice's inner vertices to which the
        // edges are stitched.
        if (edgeSteps[0] == fn[0] && edgeSteps[1] == fn[0] && edgeSteps[2] == fn[1] &&
          edgeSteps[3] == fn[1])
          zipped = false;
        else
          for (int dir = 0; dir < 2; ++dir)
            fn[dir] = std::max(fn[dir], 2);
      }
    }
    // A face of a smaller box is kept when its lattice has MinQuads quads at least (found
    // after its step counts, then).
    if (byNet && !early)
    {
      if (fn[0] * fn[1] < SharedFaces::MinQuads)
        byNet = false;
      else if (shared())
        return;
    }
    std::vector<FaceFragment>* keep =
      byId ? &this->SharedById.Begin() : (byNet ? &this->Shared.Begin() : nullptr);
    const size_t keepMax = byId ? this->SharedById.MaxFragments : this->Shared.MaxFragments;
    // The lattice follows the face's shape alone. Where its steps keep the chords of the data
    // within FaceDataTolerance (along the edges too), the data are interpolated between its
    // vertices; elsewhere the vertices carry their parameters (u, v) on the canonical net, and
    // each fragment takes the data patch at its own (interpolated linearly in screen space:
    // within the perspective tolerance of the pixel's, as the vertex-interpolated data were).
    // Its w (channel 5, PerLayer) is then bilinear in
    // (u, v): constant on a face across w, linear along w on the others. Both from the face
    // alone, the same in either cell. Without flatness the lattice has one step per pixel.
    bool params = false;
    if (flatness)
      for (int dir = 0; dir < 2; ++dir)
      {
        const int steps =
          zipped ? std::min({ fn[dir], edgeSteps[2 * dir], edgeSteps[2 * dir + 1] }) : fn[dir];
        if (!(scale * DataSteps(dcurv[dir], range, FaceDataTolerance) <= steps))
          params = true;
      }
    CubicPatchPowers data;
    double w00 = 0.0, w10 = 0.0, w01 = 0.0, w11 = 0.0;
    if (params)
    {
      wholeNet();
      double c[16];
      for (int i = 0; i < 16; ++i)
        c[i] = oc[NC * best[i] + 4];
      data.Set(c);
      w00 = cnet[0][5];
      w10 = cnet[3][5] - w00;
      w01 = cnet[12][5] - w00;
      w11 = cnet[15][5] - cnet[12][5] - w10;
    }
    // The fragments of either kind of vertex (an instance of each: the test per fragment cost
    // the rasterizer 6%).
    auto raster = [&](auto evaluate)
    {
      return [&](int x, int y, float d, float s, float wp)
      {
        if constexpr (decltype(evaluate)::value)
        {
          const float u = s, v = wp;
          s = static_cast<float>(data.At(u, v));
          wp = static_cast<float>(w00 + u * w10 + v * (w01 + u * w11));
        }
        if (keep)
        {
          if (keep->size() < keepMax)
            keep->push_back(SharedFaces::Fragment{ x, y, d, s });
          else
          {
            keep->clear(); // too large to keep: its neighbour computes it again
            keep = nullptr;
          }
        }
        fragment(x, y, d, s, wp);
      };
    };
    auto tessellate = [&](auto&& raster)
    {
      if (zipped)
      {
        // The inner lattice [1, fn - 1]^2, then the four strips between it and the edges.
        const Tile inner{ 1, fn[0] - 1, 1, fn[1] - 1 };
        // Untiled, the strips take the inner lattice's vertices from its mesh.
        const bool untiled = fn[0] <= TileSteps + 2 && fn[1] <= TileSteps + 2;
        if (untiled)
          this->FaceTile(
            frame, cnet, fn, inner.I0, inner.I1, inner.J0, inner.J1, params, box, raster);
        else
          this->TiledPatch(frame, cnet, fn, inner, params, box, raster);
        for (int e = 0; e < 4; ++e)
          this->ZipEdge(frame, cnet, fn, e, edgeSteps[e], untiled, params, box, raster);
      }
      else if (!allInFront || (fn[0] <= TileSteps && fn[1] <= TileSteps))
        this->FaceTile(frame, cnet, fn, 0, fn[0], 0, fn[1], params, box, raster);
      else
        this->TiledPatch(frame, cnet, fn, Tile{ 0, fn[0], 0, fn[1] }, params, box, raster);
    };
    if (params)
      tessellate(raster(std::true_type{}));
    else
      tessellate(raster(std::false_type{}));
    if (keep && byId)
      this->SharedById.Keep(idKey);
    else if (keep)
      this->Shared.Keep(key);
  }

  /// The neighbour's fragments of face kept in store (-1: none), given to fragment: the same
  /// pixels, depths and data bit for bit as computing the face again. They lie within this
  /// cell's box too (the face is in both cells' hulls); checked all the same. False for none.
  template <typename Store, typename Fragment>
  static bool GiveBack(Store& store, long kept, const PixelRect& box, Fragment& fragment)
  {
    if (kept < 0)
      return false;
    const FaceFragment* f = store.Fragments(kept);
    for (size_t i = 0, n = store.Count(kept); i < n; ++i)
      if (f[i].X >= box.X0 && f[i].X < box.X1 && f[i].Y >= box.Y0 && f[i].Y < box.Y1)
        fragment(f[i].X, f[i].Y, f[i].D, f[i].S, 0.f);
    store.Release(kept);
    ++store.Hits;
    return true;
  }

  /// The net's edges: e = 0, 1 the rows b = 0, 3 (along a), e = 2, 3 the columns a = 0, 3
  /// (along b), as the first index and the stride of their four control points (RenderFace's
  /// rows j = 0, 3 of each direction, in this order).
  static constexpr int EdgeFirst[4] = { 0, 12, 0, 3 };
  /// f(i) for the positions i = a + 4 b of a 4 x 4 net: its corners alone, or all 16.
  template <typename F>
  static void ForNet(bool cornersOnly, F&& f)
  {
    if (cornersOnly)
      for (int i : NetCorners)
        f(i);
    else
      for (int i = 0; i < 16; ++i)
        f(i);
  }
  static constexpr int EdgeStride[4] = { 1, 1, 4, 4 };

  /**
   * Steps along a face's edge from its four control points alone (oc channels) and what the
   * whole frame shares (the range, scales, step cap and the table tf), given the
   * screen distances d between consecutive points and the larger of their two second
   * differences (SecondDifference, curv squared; DepthDifference, ddepth), in either order with
   * the same result: so every face meeting at the edge, in this cell or its neighbours,
   * tessellates it alike (its depth tolerance from its own data, FaceFlatness). One step per
   * pixel of the control polygon, or fewer where it is flat, at least 1.
   */
  static int EdgeSteps(const double* const pts[4], const double d[3], double curv, double ddepth,
    double scale, double diag, int maxSteps, double range, const TransferFunctionTable& tf,
    float depthScale)
  {
    const double len = (d[0] + d[2]) + d[1];
    const double w0 = std::min(std::min(pts[0][2], pts[3][2]), std::min(pts[1][2], pts[2][2]));
    const double w1 = std::max(std::max(pts[0][2], pts[3][2]), std::max(pts[1][2], pts[2][2]));
    auto extinction = [&]()
    {
      const double s0 = std::min(std::min(pts[0][4], pts[3][4]), std::min(pts[1][4], pts[2][4]));
      const double s1 = std::max(std::max(pts[0][4], pts[3][4]), std::max(pts[1][4], pts[2][4]));
      return DataExtinction(tf, s0, s1, range);
    };
    return StepCount(std::min(len * scale,
                       scale *
                         FaceFlatness(std::sqrt(curv), ddepth, w1 / w0, range, depthScale,
                           tf.GetMaxExtinction(), extinction)),
      StepCap(len, diag, maxSteps), true);
  }

  /// The vertex (p, q) of the lattice fn over the net, from the Bernstein weights wa (of p)
  /// and wb (of q): the arithmetic of FaceTile, so that the vertices it shares with a strip
  /// (ZipEdge) are the same bit for bit.
  static void LatticeRow(const double (*cnet)[NF], const double* wb, double row[4][NF])
  {
    for (int a = 0; a < 4; ++a)
      for (int ch = 0; ch < NF; ++ch)
        row[a][ch] = (wb[0] * cnet[a][ch] + wb[3] * cnet[a + 12][ch]) +
          (wb[1] * cnet[a + 4][ch] + wb[2] * cnet[a + 8][ch]);
  }
  /// The point of the cubic through the four points p (NF channels) with weights wa, summed
  /// symmetrically: the same bits for the points and weights reversed.
  static void RowPoint(const double* const p[4], const double* wa, double val[NF])
  {
    for (int ch = 0; ch < NF; ++ch)
      val[ch] = (wa[0] * p[0][ch] + wa[3] * p[3][ch]) + (wa[1] * p[1][ch] + wa[2] * p[2][ch]);
  }
  static void RowPoint(const double (*row)[NF], const double* wa, double val[NF])
  {
    const double* const p[4] = { row[0], row[1], row[2], row[3] };
    RowPoint(p, wa, val);
  }

  /**
   * Scan-converts the strip between edge e of the net (its own steps n, EdgeSteps) and the
   * lattice's inner row or column next to it (fn[dir] - 1 vertices, dir the edge's direction),
   * zipped by parameter: each triangle joins two consecutive vertices of one side to the
   * current vertex of the other, advancing the side whose next parameter comes first. The
   * strips' ends are the diagonals from the corners to the inner lattice's corners, shared
   * with the neighbouring strips; the edge's vertices depend on its control points alone
   * (symmetric weights, Basis), so faces meeting there are stitched without cracks.
   */
  template <typename Fragment>
  void ZipEdge(const Frame& frame, const double (*cnet)[NF], const int fn[2], int e, int n,
    bool innerMesh, bool params, const PixelRect& box, Fragment&& fragment)
  {
    const int dir = e < 2 ? 0 : 1;
    const int m = fn[dir];          // the inner side: parameters 1..m - 1 of m
    const int across = fn[1 - dir]; // the inner row's index across: 1 or across - 1
    const int at = (e % 2 == 0) ? 1 : across - 1;
    std::vector<RasterVertex>& outer = this->ZipOuter;
    std::vector<RasterVertex>& inner = this->ZipInner;
    outer.resize(static_cast<size_t>(n) + 1);
    inner.resize(static_cast<size_t>(m) + 1);
    Basis(n, 0, n, this->Bases[0]);
    const double* pts[4];
    for (int k = 0; k < 4; ++k)
      pts[k] = cnet[EdgeFirst[e] + k * EdgeStride[e]];
    for (int i = 0; i <= n; ++i)
    {
      double val[NF];
      RowPoint(pts, &this->Bases[0][4 * static_cast<size_t>(i)], val);
      this->Project(frame, val, static_cast<float>(val[5]), outer[i]);
      // The edge's parameter along the face: a for e = 0, 1 (at b = 0, 3), b for e = 2, 3.
      if (params && dir == 0)
        SetParams(outer[i], i, e == 0 ? 0 : 1, n, 1);
      else if (params)
        SetParams(outer[i], e == 2 ? 0 : 1, i, 1, n);
    }
    // The inner side: from the inner lattice's mesh (FaceTile over [1, fn - 1]^2), or
    // evaluated as FaceTile evaluates those vertices: row q first, then the point p.
    const int np = fn[0] - 1;
    if (innerMesh)
      for (int i = 1; i < m; ++i)
        inner[i] = this->Mesh[dir == 0 ? static_cast<size_t>(at - 1) * np + (i - 1)
                                       : static_cast<size_t>(i - 1) * np + (at - 1)];
    else
    {
      Basis(fn[0], dir == 0 ? 1 : at, dir == 0 ? m - 1 : at, this->Bases[0]);
      Basis(fn[1], dir == 0 ? at : 1, dir == 0 ? at : m - 1, this->Bases[1]);
      double row[4][NF];
      for (int i = 1; i < m; ++i)
      {
        const size_t k = 4 * static_cast<size_t>(i - 1);
        if (dir == 1 || i == 1)
          LatticeRow(cnet, &this->Bases[1][dir == 1 ? k : 0], row);
        double val[NF];
        RowPoint(row, &this->Bases[0][dir == 0 ? k : 0], val);
        this->Project(frame, val, static_cast<float>(val[5]), inner[i]);
        if (params && dir == 0)
          SetParams(inner[i], i, at, fn[0], fn[1]);
        else if (params)
          SetParams(inner[i], at, i, fn[0], fn[1]);
      }
    }
    int i = 0, j = 1;
    while (i < n || j < m - 1)
    {
      // Advance the outer side when its next parameter (i + 1) / n comes no later than the
      // inner side's (j + 1) / m (exact, in integers).
      const bool advanceOuter = j == m - 1 || (i < n && int64_t(i + 1) * m <= int64_t(j + 1) * n);
      if (advanceOuter)
      {
        RasterizeTriangle(outer[i], outer[i + 1], inner[j], box, fragment);
        ++i;
      }
      else
      {
        RasterizeTriangle(outer[i], inner[j + 1], inner[j], box, fragment);
        ++j;
      }
    }
  }

  /**
   * Scan-converts the bicubic patch net (its lattice fn larger than a tile, in front of the
   * viewer) in tiles of at most TileSteps steps per direction, halving the lattice until they
   * are; pieces of the patch whose control points' hull lies outside box are dropped on the
   * way. A vertex is evaluated from the whole net as in an untiled patch (FaceTile), so tiles
   * meet without cracks and a face shared by two cells stays identical in both. Work is
   * bounded by the tiles over box, not by the patch's size on screen. Returns the vertices
   * evaluated.
   */
  template <typename Fragment>
  long long TiledPatch(const Frame& frame, const double (*net)[NF], const int fn[2],
    const Tile& lattice, bool params, const PixelRect& box, Fragment&& fragment)
  {
    long long vertices = 0;
    this->TileStack.assign(1, lattice);
    while (!this->TileStack.empty())
    {
      const Tile t = this->TileStack.back();
      this->TileStack.pop_back();
      double piece[16][3];
      const double t0[2] = { static_cast<double>(t.I0) / fn[0], static_cast<double>(t.J0) / fn[1] };
      const double t1[2] = { static_cast<double>(t.I1) / fn[0], static_cast<double>(t.J1) / fn[1] };
      for (int b = 0; b < 4; ++b)
        for (int ch = 0; ch < 3; ++ch)
        {
          const double c[4] = { net[4 * b][ch], net[4 * b + 1][ch], net[4 * b + 2][ch],
            net[4 * b + 3][ch] };
          double o[4];
          CubicPiece(c, t0[0], t1[0], o);
          for (int a = 0; a < 4; ++a)
            piece[a + 4 * b][ch] = o[a];
        }
      for (int a = 0; a < 4; ++a)
        for (int ch = 0; ch < 3; ++ch)
        {
          const double c[4] = { piece[a][ch], piece[a + 4][ch], piece[a + 8][ch],
            piece[a + 12][ch] };
          double o[4];
          CubicPiece(c, t0[1], t1[1], o);
          for (int b = 0; b < 4; ++b)
            piece[a + 4 * b][ch] = o[b];
        }
      if (!PieceMayCover(frame, piece, box))
        continue;
      if (t.I1 - t.I0 <= TileSteps && t.J1 - t.J0 <= TileSteps)
      {
        this->FaceTile(frame, net, fn, t.I0, t.I1, t.J0, t.J1, params, box, fragment);
        vertices += static_cast<long long>(this->Mesh.size());
        continue;
      }
      const int im = t.I1 - t.I0 > TileSteps ? (t.I0 + t.I1) / 2 : t.I1;
      const int jm = t.J1 - t.J0 > TileSteps ? (t.J0 + t.J1) / 2 : t.J1;
      for (int hj = 0; hj < (jm < t.J1 ? 2 : 1); ++hj)
        for (int hi = 0; hi < (im < t.I1 ? 2 : 1); ++hi)
          this->TileStack.push_back(
            Tile{ hi ? im : t.I0, hi ? t.I1 : im, hj ? jm : t.J0, hj ? t.J1 : jm });
    }
    return vertices;
  }

  /**
   * The vertices p in [p0, p1], q in [q0, q1] of the face lattice fn over the canonical net,
   * scan-converted within box. Factorised by direction: the four curves of the row q first,
   * then a point on them (the same arithmetic in both cells of a shared face, whose canonical
   * net is the same, and in every tile).
   */
  template <typename Fragment>
  void FaceTile(const Frame& frame, const double (*cnet)[NF], const int fn[2], int p0, int p1,
    int q0, int q1, bool params, const PixelRect& box, Fragment&& fragment)
  {
    if (fn[0] == 1 && fn[1] == 1 && p0 == 0 && p1 == 1 && q0 == 0 && q1 == 1)
    {
      // One quad (a flat face, a small sheet): its vertices are the net's corners, what the
      // evaluation below gives (Bernstein weights exactly 1 and 0 at the ends).
      this->Mesh.resize(4);
      const int corners[4] = { 0, 3, 12, 15 };
      for (int i = 0; i < 4; ++i)
      {
        const double* c = cnet[corners[i]];
        RasterVertex& m = this->Mesh[static_cast<size_t>(i)];
        this->Project(frame, c, static_cast<float>(c[5]), m);
        if (params)
          SetParams(m, i % 2, i / 2, 1, 1);
      }
      RasterizeMesh(this->Mesh.data(), 1, 1, box, fragment);
      return;
    }
    Basis(fn[0], p0, p1, this->Bases[0]);
    Basis(fn[1], q0, q1, this->Bases[1]);
    const int np = p1 - p0 + 1;
    this->Mesh.resize(static_cast<size_t>(np) * (q1 - q0 + 1));
    for (int q = q0; q <= q1; ++q)
    {
      double row[4][NF];
      LatticeRow(cnet, &this->Bases[1][4 * static_cast<size_t>(q - q0)], row);
      for (int p = p0; p <= p1; ++p)
      {
        double val[NF];
        RowPoint(row, &this->Bases[0][4 * static_cast<size_t>(p - p0)], val);
        RasterVertex& m = this->Mesh[static_cast<size_t>(q - q0) * np + (p - p0)];
        this->Project(frame, val, static_cast<float>(val[5]), m);
        if (params)
          SetParams(m, p, q, fn[0], fn[1]);
      }
    }
    RasterizeMesh(this->Mesh.data(), p1 - p0, q1 - q0, box, fragment);
  }

  /**
   * The interior sheets 1 .. nw - 1, front to back, evaluated directly rather than by forward
   * differences: each sheet's bicubic patch (the cell's w curves at r / nw) is evaluated on
   * its lattice as a face is (FaceTile), in tiles of which only those over box are computed
   * (TiledPatch) where the lattice is larger than a tile (a cell larger than the image), at
   * once where it is small (cheaper than the forward differences' set-up). With params the
   * vertices carry their (u, v) and the fragments take the sheet's data patch there
   * (Evaluating).
   */
  template <typename SheetFragment>
  void DirectSheets(const Frame& frame, const double* oc, int nu, int nv, int nw, bool params,
    const PixelRect& box, RenderStatistics& stats, SheetFragment&& sheetFragment)
  {
    const int n[2] = { nu, nv };
    for (int r = 1; r < nw; ++r)
    {
      double wb[4], derivative[4];
      CubicBasis(static_cast<double>(r) / nw, wb, derivative);
      double sheet[16][NF];
      for (int i = 0; i < 16; ++i)
      {
        for (int ch = 0; ch < 5; ++ch)
          sheet[i][ch] = AlongW(oc, wb, i, ch);
        sheet[i][5] = static_cast<double>(r) / nw;
      }
      auto tessellate = [&](auto&& fragment)
      {
        if (nu <= TileSteps && nv <= TileSteps)
        {
          this->FaceTile(frame, sheet, n, 0, nu, 0, nv, params, box, fragment);
          stats.Samples += static_cast<long long>(this->Mesh.size());
        }
        else
          stats.Samples +=
            this->TiledPatch(frame, sheet, n, Tile{ 0, nu, 0, nv }, params, box, fragment);
      };
      if (params)
      {
        // The vertices carry their (u, v), each fragment takes the sheet's data there.
        double c[16];
        for (int i = 0; i < 16; ++i)
          c[i] = sheet[i][4];
        CubicPatchPowers data;
        data.Set(c);
        tessellate(Evaluating(data, sheetFragment(r)));
      }
      else
        tessellate(sheetFragment(r));
    }
  }

  /// Channel ch of point i (a + 4 b) of the sheet at the w of the Bernstein weights wb: the
  /// cell's w curve through it (DirectSheets, and the forward differences' data patch).
  static double AlongW(const double* oc, const double wb[4], int i, int ch)
  {
    return wb[0] * oc[NC * i + ch] + wb[1] * oc[NC * (i + 16) + ch] +
      wb[2] * oc[NC * (i + 32) + ch] + wb[3] * oc[NC * (i + 48) + ch];
  }

  /// A vertex of a face or a sheet carries its parameters on its net, (p / np, q / nq), in place
  /// of its data and w (its fragments evaluate the data there: RenderFace, Evaluating).
  static void SetParams(RasterVertex& v, int p, int q, int np, int nq)
  {
    v.Value = static_cast<float>(static_cast<double>(p) / np);
    v.W = static_cast<float>(static_cast<double>(q) / nq);
  }

  static void Project(const Frame& frame, const double* val, float wp, RasterVertex& out)
  {
    out.Valid = val[2] > 0.0 && val[3] >= frame.NearDepth;
    out.Depth = static_cast<float>(val[3]);
    out.Value = static_cast<float>(val[4]);
    out.W = wp;
    if (out.Valid)
    {
      double sx, sy;
      frame.Screen(val[0], val[1], val[2], sx, sy);
      SetScreenPosition(out, sx, sy);
    }
  }

  /**
   * Twice the largest distance of the cell's data from an affine function of position: max -
   * min over the 64 control points of d - g . p (world position p, data d; ctrl), g the data's
   * gradient in world space across the cell's corners (any g bounds it: the data less an affine
   * function of position are a Bezier function of those values, within their hull). Along a
   * straight ray through the cell the data then differ from a linear function by at most half
   * of it. +inf where the corners' frame is singular or a residual not finite.
   */
  static double AffineSpread(const double* ctrl)
  {
    auto at = [ctrl](int i)
    { return glm::dvec4(ctrl[4 * i], ctrl[4 * i + 1], ctrl[4 * i + 2], ctrl[4 * i + 3]); };
    // The mean of the four edges along each axis (corners i + 4 j + 16 k, i, j, k in 0 and 3).
    auto along = [&at](int a, int b, int c, int d, int stride)
    {
      return 0.25 *
        ((at(a + stride) - at(a)) + (at(b + stride) - at(b)) + (at(c + stride) - at(c)) +
          (at(d + stride) - at(d)));
    };
    const glm::dvec4 du = along(0, 12, 48, 60, 3), dv = along(0, 3, 48, 51, 12),
                     dw = along(0, 3, 12, 15, 48);
    // The data's derivatives along the axes are g . (the position's): rows of the frame.
    const glm::dmat3 frame =
      glm::transpose(glm::dmat3(glm::dvec3(du), glm::dvec3(dv), glm::dvec3(dw)));
    const double det = glm::determinant(frame);
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
      return std::numeric_limits<double>::infinity();
    const glm::dvec3 g = glm::inverse(frame) * glm::dvec3(du.w, dv.w, dw.w);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < 64; ++i)
    {
      const double* p = ctrl + 4 * i;
      const double r = p[3] - (g.x * p[0] + g.y * p[1] + g.z * p[2]);
      if (!std::isfinite(r))
        return std::numeric_limits<double>::infinity(); // g near overflow
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    return hi >= lo ? hi - lo : std::numeric_limits<double>::infinity();
  }

  /// What Segment multiplies a segment's length by: 1 / the unit distance (Physical) or 1 / the
  /// thickness (PerLayer), once per cell (a division per segment was 2% of a combustor frame).
  static double SegmentScale(const RenderSettings& settings)
  {
    return 1.0 /
      (settings.Opacity == OpacityMode::PerLayer ? settings.Thickness : settings.UnitDistance);
  }

  /// Composites the ray segment a -> b (a.D < b.D) at pixel pix (keeps it, deferred); perLength
  /// is SegmentScale(settings).
  BV_ALWAYS_INLINE void Segment(Frame& frame, size_t pix, const Hit& a, const Hit& b,
    const TransferFunctionTable& tf, const RenderSettings& settings, double perLength,
    RenderStatistics& stats)
  {
    Pixel& out = frame.Color[pix];
    const float opaque = frame.OpaqueDepth[pix];
    if (out.Saturated() || !(a.D < opaque))
    {
      ++stats.Hidden;
      return;
    }
    float t = 1.f, d1 = b.D;
    if (d1 > opaque)
    {
      t = (opaque - a.D) / (b.D - a.D);
      d1 = opaque;
    }
    const float s = a.S + 0.5f * t * (b.S - a.S);
    float c[5];
    tf.Lookup(s, c);
    double alpha;
    switch (settings.Opacity)
    {
      case OpacityMode::Physical:
      {
        const double ds = (d1 - a.D) * static_cast<double>(frame.RayFactor[pix]);
        alpha = OneMinusExp(c[4] * ds * perLength);
        break;
      }
      case OpacityMode::PerLayer:
        alpha = OneMinusExp(c[4] * t * std::fabs(b.W - a.W) * perLength);
        break;
      default:
        alpha = c[3];
    }
    ++stats.Composited;
    if (!(alpha > 0.0))
      return;
    if (this->Deferred)
    {
      this->Fragments.push_back(Fragment{ pix, a.D, c[0], c[1], c[2], static_cast<float>(alpha) });
      if (this->Fragments.size() >= std::max<size_t>(this->MaxFragments, 1))
      {
        this->CompositeFragments(frame);
        ++stats.Overflows;
      }
      return;
    }
    if (!(frame.FrontDepth[pix] < std::numeric_limits<float>::infinity()))
      frame.FrontDepth[pix] = a.D;
    CompositeUnder(out, c[0], c[1], c[2], static_cast<float>(alpha));
  }

  struct Fragment
  {
    size_t Pixel;
    float D, R, G, B, A; // start depth, straight colour, opacity
  };
  bool Deferred = false;
  std::vector<Fragment> Fragments;

  /// Composites the kept fragments, per pixel by depth, and drops them.
  void CompositeFragments(Frame& frame)
  {
    std::stable_sort(this->Fragments.begin(), this->Fragments.end(),
      [](const Fragment& a, const Fragment& b)
      { return a.Pixel < b.Pixel || (a.Pixel == b.Pixel && a.D < b.D); });
    for (const Fragment& f : this->Fragments)
    {
      Pixel& out = frame.Color[f.Pixel];
      if (out.Saturated())
        continue;
      if (!(frame.FrontDepth[f.Pixel] < std::numeric_limits<float>::infinity()))
        frame.FrontDepth[f.Pixel] = f.D;
      CompositeUnder(out, f.R, f.G, f.B, f.A);
    }
    this->Fragments.clear();
  }

public:
  /// Faces rendered by one cell, kept for its neighbour (not in PerLayer mode): by their
  /// control nets, and by the ids RenderCell was given.
  SharedFaces Shared;
  SharedFaceIds SharedById;
  /// Faces skipped because their control points' screen box holds no pixel centre.
  long long EmptyFaces = 0;
  /// Whether RenderCell tests a cell for faces that are all one quad (QuadFaces), which then
  /// skip their own step analysis: the same image either way (off only to test that).
  bool FindQuadFaces = true;
  /// Cells whose faces QuadFaces found all one quad.
  long long QuadCells = 0;

private:
  uint64_t TableSerial = 0; // the table the kept faces were computed with
  ForwardDifferencer FD;
  std::vector<double> Sheet;
  std::vector<double> Bases[2];
  std::vector<RasterVertex> Mesh;
  std::vector<Hit> Entry, Exit, Prev;
  std::vector<Hit> FaceHits, GapStart, GapEnd;
  using HitCount = uint8_t; ///< face hits per pixel of the cell's box
  std::vector<HitCount> FaceHitCount;
  static constexpr HitCount OpenExit = 6; ///< one face hit, the exit taken from the sheets
  std::vector<int> Stamp;

  template <typename T>
  static size_t Bytes(const std::vector<T>& v)
  {
    return v.capacity() * sizeof(T);
  }
  /// Bytes of the per-pixel state (MemorySize, Trim).
  size_t PixelStateBytes() const
  {
    return Bytes(this->Entry) + Bytes(this->Exit) + Bytes(this->Prev) + Bytes(this->FaceHits) +
      Bytes(this->GapStart) + Bytes(this->GapEnd) + Bytes(this->FaceHitCount) + Bytes(this->Stamp);
  }
};

} // namespace bv

#endif
