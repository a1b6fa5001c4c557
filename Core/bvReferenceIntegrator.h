// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvReferenceIntegrator.h
 * @brief The reference renderer: per pixel, the exact ray intervals inside every cell (by
 * inverting the cell's tricubic map with Newton's method) and an adaptive integration of the
 * emission-absorption model along them (VTK-free, C++17 + GLM). Slow and exact; it measures the
 * forward-difference renderer (bvCellRenderer.h), it does not replace it.
 *
 * It renders the same cells (the same 64 control points), with the same transfer-function table
 * (TransferFunctionTable) and opacity conventions as CellRenderer, into the same Frame:
 * - Physical: absorption kappa(s) = -ln(1 - a(s)) / u per unit length along the ray, u the unit
 *   distance (VTK's ScalarOpacityUnitDistance), emission kappa(s) rgb(s): the limit of
 *   CellRenderer's segments 1 - (1 - a)^(ds / u) as they shrink;
 * - PerLayer: absorption -ln(1 - a(s)) / N per unit of the cell's parametric sheet coordinate
 *   (the axis CellRenderer::SheetAxis picks), the limit of eq. 8's layers 1 - (1 - a)^(dw / N).
 * The None mode (the raw table opacity per segment) depends on the segment count and has no
 * limit; the reference does not apply to it.
 *
 * Per pixel and cell (rays and cells in view coordinates, t the length along the ray):
 * - a strongly curved cell is first split by de Casteljau subdivision into pieces that bend
 *   little (SplitReferenceCell), so that the inversion below is well posed from anywhere in a
 *   piece's box; the pieces share their faces exactly;
 * - the ray is clipped to the box of the piece's control points and to three slabs along its
 *   edge directions (their convex hull holds the piece), to the near plane and to the opaque
 *   depth;
 * - it is sampled at 5 points and each is mapped back to parameters (u, v, w) by Newton's method,
 *   seeded from the previous sample clamped into the cell (continuation along the ray) and,
 *   where that fails, from the centre; a point is inside when its parameters
 *   lie in [0, 1]^3;
 * - a change from outside to inside between samples is located by Illinois regula falsi on the
 *   outside measure g = max(-u, u - 1, -v, v - 1, -w, w - 1) to CrossingTolerance; a sample
 *   outside whose g is a local minimum below 1/4 (and not bounded above 0 by the lines through
 *   its neighbours, g being close to convex on a flat piece) is refined by golden-section search
 *   for a ray that grazes the cell between samples, to GrazingResolution;
 * - the pixel's intervals of all cells are sorted by their entry and composited front to back;
 *   each is cut into pieces, each piece composited with the transfer function at its midpoint;
 *   a piece is halved until one piece and its two halves agree to Tolerance * length /
 *   ReferenceLength and the data changes across it by at most 16 table entries (MaxPieces per
 *   interval at most, so that wild data cannot take unbounded time).
 * Where cells overlap (a ray running within a shared face, a grid folding over itself) the ray
 * is integrated once, through the cell it entered first; the forward-difference renderer
 * composites every cell, so folds are where the two differ by design.
 */
#ifndef bvReferenceIntegrator_h
#define bvReferenceIntegrator_h

#include "bvBernstein.h"
#include "bvCellRenderer.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace bv
{

struct ReferenceSettings
{
  OpacityMode Opacity = OpacityMode::Physical; ///< Physical or PerLayer
  double UnitDistance = 1.0;                   ///< ScalarOpacityUnitDistance (Physical)
  double Thickness = 1.0;                      ///< PerLayer: N of the non-linear transfer function
  /// Integration error bound of a pixel's premultiplied RGBA along ReferenceLength of ray.
  double Tolerance = 1e-4;
  double ReferenceLength = 1.0; ///< typically the volume's diagonal
  int MaxDepth = 24;            ///< halvings of a piece at most
  int MaxPieces = 4096;         ///< pieces per interval at most (bounds the work on wild data)
};

/// A cell prepared for the reference: control points in view coordinates, bounds, sheet axis.
struct ReferenceCell
{
  std::array<double, 64 * 4> Ctrl; ///< x, y, z (view coordinates), data
  glm::dvec3 Lo{ 0.0 }, Hi{ 0.0 }; ///< box of the control points
  PixelRect Box;                   ///< screen box (CellRenderer::CellBounds)
  int SheetAxis = 2;               ///< PerLayer's parametric axis
  double AxisScale = 1.0;          ///< extent along SheetAxis within the parent cell
  double Scale = 1.0;              ///< box diagonal
  /// Three more slabs holding the control points: normals of the parallelepiped spanned by the
  /// cell's mean edge directions, and the control points' range along each (tight for thin,
  /// sheared cells whose axis-aligned box is mostly empty).
  glm::dvec3 SlabNormal[3];
  double SlabLo[3] = { 0, 0, 0 }, SlabHi[3] = { 0, 0, 0 };

  /// From 64 control points of 4 channels in world coordinates, with the given sheet axis (a
  /// piece of a split cell keeps its parent's) or, for sheetAxis < 0, its own. False when a
  /// control point is not finite.
  bool Set(const double* ctrl, const Frame& frame, int sheetAxis = -1, double axisScale = 1.0)
  {
    double minDepth = 0.0;
    if (!CellRenderer::CellBounds(ctrl, frame, frame.Bounds(), this->Box, minDepth))
      return false;
    glm::dvec3 view[64];
    this->Lo = glm::dvec3(std::numeric_limits<double>::infinity());
    this->Hi = -this->Lo;
    for (int i = 0; i < 64; ++i)
    {
      const double* p = ctrl + 4 * i;
      const glm::dvec4 v = frame.WorldToView * glm::dvec4(p[0], p[1], p[2], 1.0);
      view[i] = glm::dvec3(v) / v.w;
      for (int k = 0; k < 3; ++k)
        this->Ctrl[4 * i + k] = view[i][k];
      this->Ctrl[4 * i + 3] = p[3];
      this->Lo = glm::min(this->Lo, view[i]);
      this->Hi = glm::max(this->Hi, view[i]);
    }
    bool away = true;
    this->SheetAxis = sheetAxis >= 0 ? sheetAxis : CellRenderer::SheetAxis(ctrl, frame, away);
    this->AxisScale = axisScale;
    this->Scale = std::max(glm::length(this->Hi - this->Lo), 1e-300);
    glm::dvec3 edge[3];
    CellRenderer::EdgeSums(view, edge);
    for (int axis = 0; axis < 3; ++axis)
    {
      glm::dvec3 n = glm::cross(edge[(axis + 1) % 3], edge[(axis + 2) % 3]);
      const double len = glm::length(n);
      this->SlabNormal[axis] = len > 0.0 && std::isfinite(len) ? n / len : glm::dvec3(0.0);
      this->SlabLo[axis] = std::numeric_limits<double>::infinity();
      this->SlabHi[axis] = -this->SlabLo[axis];
      for (int i = 0; i < 64; ++i)
      {
        const double d = glm::dot(this->SlabNormal[axis], view[i]);
        this->SlabLo[axis] = std::min(this->SlabLo[axis], d);
        this->SlabHi[axis] = std::max(this->SlabHi[axis], d);
      }
    }
    return std::isfinite(this->Scale);
  }
};

/**
 * How far a solid bends along axis: the largest distance of a row's inner control points from
 * the positions 1/3 and 2/3 along the chord between its ends (0 for a map affine along axis),
 * over the 16 rows. Geometry channels 0-2 of 4.
 */
inline double SolidBend(const double* ctrl, int axis)
{
  double bend = 0.0;
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k < 4; ++k)
    {
      glm::dvec3 p[4];
      for (int i = 0; i < 4; ++i)
      {
        const double* c = ctrl + 4 * AxisIndex(axis, i, j, k);
        p[i] = glm::dvec3(c[0], c[1], c[2]);
      }
      bend = std::max(bend, glm::length(p[1] - (2.0 * p[0] + p[3]) / 3.0));
      bend = std::max(bend, glm::length(p[2] - (p[0] + 2.0 * p[3]) / 3.0));
    }
  return bend;
}

/**
 * Appends to out the reference cells of one cell (64 control points of 4 channels, world
 * coordinates): the cell split in halves by de Casteljau subdivision, along the axis that bends
 * most, until every piece bends by at most flatness times its size (or maxSplits halvings), so
 * that Newton's method inverts each piece from anywhere in its box. The pieces share their faces'
 * control points exactly and keep the parent's sheet axis. False when a control point is not
 * finite.
 */
inline bool SplitReferenceCell(const double* ctrl, const Frame& frame,
  std::vector<ReferenceCell>& out, double flatness = 0.03, int maxSplits = 9)
{
  for (int i = 0; i < 256; ++i)
    if (!std::isfinite(ctrl[i]))
      return false;
  bool away = true;
  const int axis = CellRenderer::SheetAxis(ctrl, frame, away);
  struct Piece
  {
    std::array<double, 256> C;
    double Extent; // along the sheet axis, in the parent's parameters
    int Splits;
  };
  std::vector<Piece> stack;
  stack.push_back(Piece{ {}, 1.0, 0 });
  std::copy(ctrl, ctrl + 256, stack.back().C.begin());
  while (!stack.empty())
  {
    Piece piece = stack.back();
    stack.pop_back();
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (int i = 0; i < 64; ++i)
    {
      const glm::dvec3 q(piece.C[4 * i], piece.C[4 * i + 1], piece.C[4 * i + 2]);
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    const double size = glm::length(hi - lo);
    int worst = 0;
    double bend[3];
    for (int a = 0; a < 3; ++a)
    {
      bend[a] = SolidBend(piece.C.data(), a);
      if (bend[a] > bend[worst])
        worst = a;
    }
    if (piece.Splits >= maxSplits || !(bend[worst] > flatness * size))
    {
      out.emplace_back();
      if (!out.back().Set(piece.C.data(), frame, axis, piece.Extent))
      {
        out.pop_back();
        return false;
      }
      continue;
    }
    Piece lower{ {}, piece.Extent * (worst == axis ? 0.5 : 1.0), piece.Splits + 1 };
    Piece upper = lower;
    SubdivideSolid(piece.C.data(), 4, worst, 0.5, lower.C.data(), upper.C.data());
    stack.push_back(upper);
    stack.push_back(lower);
  }
  return true;
}

class ReferenceRenderer
{
public:
  struct Ray
  {
    glm::dvec3 O{ 0.0 }, D{ 0.0, 0.0, -1.0 }; ///< origin on the near plane, unit direction
    double TMax = 0.0;                        ///< far plane
  };
  /// A point of a ray mapped into a cell: parameters, data, outside measure (+inf: not found).
  struct RayPoint
  {
    double T = 0.0;
    glm::dvec3 P{ 0.5 };
    double S = 0.0;
    double G = std::numeric_limits<double>::infinity();
    bool Inside() const { return this->G <= 0.0; }
  };
  struct Interval
  {
    RayPoint A, B; ///< entry and exit, A.T < B.T
    int64_t Cell = -1;
  };

  /// Absolute length tolerance of the located cell entries and exits, relative to cell size.
  static constexpr double CrossingTolerance = 1e-10;

  /// Golden-section searches for grazing rays stop at this length, relative to the piece's size:
  /// a ray inside a piece for less than that between two samples may be missed.
  static constexpr double GrazingResolution = 1e-3;

  /// The ray of pixel (x, y) of frame, in view coordinates.
  static Ray PixelRay(const Frame& frame, const glm::dmat4& clipToView, int x, int y)
  {
    const double nx = 2.0 * (x + 0.5) / frame.Width - 1.0;
    const double ny = 2.0 * (y + 0.5) / frame.Height - 1.0;
    auto unproject = [&clipToView](double px, double py, double pz)
    {
      const glm::dvec4 p = clipToView * glm::dvec4(px, py, pz, 1.0);
      return glm::dvec3(p) / p.w;
    };
    Ray ray;
    ray.O = unproject(nx, ny, -1.0);
    const glm::dvec3 d = unproject(nx, ny, 1.0) - ray.O;
    ray.TMax = glm::length(d);
    ray.D = ray.TMax > 0.0 ? d / ray.TMax : glm::dvec3(0, 0, -1);
    return ray;
  }

  /// Parameters this far outside [0, 1]^3 still count as inside: a ray running within a face
  /// shared by two cells then belongs to both (and is integrated once) rather than to neither.
  static constexpr double InsideTolerance = 1e-9;

  /// Outside measure of parameters p: <= 0 inside [0, 1]^3 (within InsideTolerance), else the
  /// largest excess.
  static double Outside(const glm::dvec3& p)
  {
    double g = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
      g = std::max(g, std::max(-p[k], p[k] - 1.0));
    return g - InsideTolerance;
  }

  /**
   * Value and parametric derivatives of the 4 channels at p: EvaluateSolidDerivatives
   * factorised axis by axis (768 multiply-adds instead of 1280; the inner loop of the reference).
   */
  static void Evaluate(const double* ctrl, const glm::dvec3& p, double out[4], double du[4],
    double dv[4], double dw[4])
  {
    double bu[4], dbu[4], bv_[4], dbv[4], bw[4], dbw[4];
    CubicBasis(p.x, bu, dbu);
    CubicBasis(p.y, bv_, dbv);
    CubicBasis(p.z, bw, dbw);
    for (int ch = 0; ch < 4; ++ch)
      out[ch] = du[ch] = dv[ch] = dw[ch] = 0.0;
    for (int c = 0; c < 4; ++c)
    {
      double s[4] = { 0, 0, 0, 0 }, su[4] = { 0, 0, 0, 0 }, sv[4] = { 0, 0, 0, 0 };
      for (int b = 0; b < 4; ++b)
      {
        double r[4] = { 0, 0, 0, 0 }, ru[4] = { 0, 0, 0, 0 };
        const double* row = ctrl + 4 * (4 * b + 16 * c);
        for (int a = 0; a < 4; ++a)
          for (int ch = 0; ch < 4; ++ch)
          {
            r[ch] += bu[a] * row[4 * a + ch];
            ru[ch] += dbu[a] * row[4 * a + ch];
          }
        for (int ch = 0; ch < 4; ++ch)
        {
          s[ch] += bv_[b] * r[ch];
          su[ch] += bv_[b] * ru[ch];
          sv[ch] += dbv[b] * r[ch];
        }
      }
      for (int ch = 0; ch < 4; ++ch)
      {
        out[ch] += bw[c] * s[ch];
        du[ch] += bw[c] * su[ch];
        dv[ch] += bw[c] * sv[ch];
        dw[ch] += dbw[c] * s[ch];
      }
    }
  }

  /**
   * Solves X(p) = x for the parameters p of the cell's map by damped Newton iteration from p.
   * On success p holds the solution (|X(p) - x| <= tol) and s the data there. Fails on a
   * singular Jacobian, when the iterate leaves [-2, 3]^3 or after 24 iterations.
   */
  static bool Invert(const double* ctrl, const glm::dvec3& x, double tol, glm::dvec3& p, double& s)
  {
    for (int it = 0; it < 24; ++it)
    {
      double out[4], du[4], dv[4], dw[4];
      Evaluate(ctrl, p, out, du, dv, dw);
      const glm::dvec3 r = x - glm::dvec3(out[0], out[1], out[2]);
      s = out[3];
      if (glm::length(r) <= tol)
        return true;
      const glm::dmat3 jac(glm::dvec3(du[0], du[1], du[2]), glm::dvec3(dv[0], dv[1], dv[2]),
        glm::dvec3(dw[0], dw[1], dw[2]));
      const double det = glm::determinant(jac);
      if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
        return false;
      glm::dvec3 step = glm::inverse(jac) * r;
      const double m = std::max(std::fabs(step.x), std::max(std::fabs(step.y), std::fabs(step.z)));
      if (!std::isfinite(m))
        return false;
      if (m > 0.5)
        step *= 0.5 / m;
      p += step;
      if (std::fabs(p.x - 0.5) > 2.5 || std::fabs(p.y - 0.5) > 2.5 || std::fabs(p.z - 0.5) > 2.5)
        return false;
    }
    return false;
  }

  /**
   * The intervals of ray inside cell between t0 and t1 (appended to out, cell index c).
   * Returns the number of parameter evaluations (Newton solves) it took.
   */
  static long long RayIntervals(const ReferenceCell& cell, int64_t c, const Ray& ray, double t0,
    double t1, std::vector<Interval>& out)
  {
    // Clip to the control points' box and their three edge-aligned slabs.
    double lo = t0, hi = t1;
    const double pad = 1e-9 * cell.Scale;
    auto slab = [&](const glm::dvec3& n, double a, double b)
    {
      const double o = glm::dot(n, ray.O), d = glm::dot(n, ray.D);
      a -= pad;
      b += pad;
      if (d == 0.0)
      {
        if (o < a || o > b)
          hi = -std::numeric_limits<double>::infinity();
        return;
      }
      double ta = (a - o) / d, tb = (b - o) / d;
      if (ta > tb)
        std::swap(ta, tb);
      lo = std::max(lo, ta);
      hi = std::min(hi, tb);
    };
    for (int k = 0; k < 3; ++k)
    {
      glm::dvec3 axis(0.0);
      axis[k] = 1.0;
      slab(axis, cell.Lo[k], cell.Hi[k]);
      if (glm::dot(cell.SlabNormal[k], cell.SlabNormal[k]) > 0.0)
        slab(cell.SlabNormal[k], cell.SlabLo[k], cell.SlabHi[k]);
    }
    if (!(hi > lo))
      return 0;
    Tracker tr{ cell, ray, 0 };
    constexpr int K = 4;
    std::vector<RayPoint> pts;
    pts.reserve(2 * K + 2);
    glm::dvec3 seed(0.5);
    for (int i = 0; i <= K; ++i)
    {
      pts.push_back(tr.At(lo + (hi - lo) * i / K, seed));
      if (std::isfinite(pts.back().G))
        seed = pts.back().P;
    }
    // Rays grazing the cell between two samples: refine local minima of g (at the ends too,
    // where the cell touches its box).
    bool anyInside = false;
    for (const RayPoint& p : pts)
      anyInside = anyInside || p.Inside();
    for (int i = K; i >= 0; --i)
    {
      const RayPoint& m = pts[i];
      const double before = i > 0 ? pts[i - 1].G : std::numeric_limits<double>::infinity();
      const double after = i < K ? pts[i + 1].G : std::numeric_limits<double>::infinity();
      if (m.Inside() || !(m.G < 0.25) || !(m.G < before) || !(m.G <= after))
        continue;
      // A piece bends little, so g is close to convex along the ray: below the lines through
      // the samples on either side, extended towards m. Skip when those bound g well above 0.
      double bound = -std::numeric_limits<double>::infinity();
      auto line = [&](int p, int q, double t)
      { return pts[p].G + (pts[q].G - pts[p].G) * (t - pts[p].T) / (pts[q].T - pts[p].T); };
      const bool left = i >= 2 && std::isfinite(pts[i - 2].G) && std::isfinite(pts[i - 1].G);
      const bool right = i + 2 <= K && std::isfinite(pts[i + 2].G) && std::isfinite(pts[i + 1].G);
      if (left && right)
      {
        // The two outer lines meet above [t_(i-1), t_(i+1)] at the lowest value convexity allows.
        const double sl = (pts[i - 1].G - pts[i - 2].G) / (pts[i - 1].T - pts[i - 2].T);
        const double sr = (pts[i + 2].G - pts[i + 1].G) / (pts[i + 2].T - pts[i + 1].T);
        if (sr > sl)
        {
          const double t =
            (pts[i + 1].G - pts[i - 1].G + sl * pts[i - 1].T - sr * pts[i + 1].T) / (sl - sr);
          bound = line(i - 2, i - 1, std::min(std::max(t, pts[i - 1].T), pts[i + 1].T));
        }
      }
      else if (i == 0 && right)
        bound = line(i + 1, i + 2, pts[0].T);
      else if (i == K && left)
        bound = line(i - 2, i - 1, pts[K].T);
      // An outside local minimum beside inside samples means g is not convex here (the ray
      // leaves the piece and comes back, e.g. through a twisted wall): always refine then.
      if (bound > 0.02 && !anyInside)
        continue;
      const RayPoint best = tr.Graze(pts[std::max(i - 1, 0)], m, pts[std::min(i + 1, K)]);
      if (best.Inside())
        pts.insert(pts.begin() + (best.T < m.T ? i : i + 1), best);
    }
    // Intervals between located crossings.
    bool inside = pts[0].Inside();
    RayPoint entry = pts[0];
    for (size_t i = 1; i < pts.size(); ++i)
    {
      if (pts[i].Inside() == inside)
        continue;
      const RayPoint x = tr.Crossing(pts[i - 1], pts[i]);
      if (!inside)
        entry = x;
      else if (x.T > entry.T)
        out.push_back(Interval{ entry, x, c });
      inside = !inside;
    }
    if (inside && pts.back().T > entry.T)
      out.push_back(Interval{ entry, pts.back(), c });
    return tr.Evaluations;
  }

  /**
   * Renders rows [y0, y1) of frame from the cells whose indices candidates lists (those whose
   * box meets the rows, any order). Pixels already holding colour are composited under.
   */
  void RenderRows(const std::vector<ReferenceCell>& cells, const std::vector<int64_t>& candidates,
    const TransferFunctionTable& tf, const ReferenceSettings& settings, Frame& frame, int y0,
    int y1, RenderStatistics& stats)
  {
    y0 = std::max(y0, 0);
    y1 = std::min(y1, frame.Height);
    if (y1 <= y0 || frame.Width < 1 || tf.Empty())
      return;
    const glm::dmat4 clipToView = glm::inverse(frame.ViewToClip);
    const int W = frame.Width;
    this->Lists.resize(static_cast<size_t>(W) * (y1 - y0));
    for (auto& l : this->Lists)
      l.clear();
    this->Rays.resize(this->Lists.size());
    this->TEnd.resize(this->Lists.size());
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x)
      {
        const size_t l = static_cast<size_t>(y - y0) * W + x;
        const Ray ray = PixelRay(frame, clipToView, x, y);
        this->Rays[l] = ray;
        double tEnd = ray.TMax;
        const float opaque = frame.OpaqueDepth[static_cast<size_t>(y) * W + x];
        if (std::isfinite(opaque) && ray.D.z < 0.0)
          tEnd = std::min(tEnd, (-static_cast<double>(opaque) - ray.O.z) / ray.D.z);
        this->TEnd[l] = tEnd;
      }
    for (int64_t c : candidates)
    {
      const ReferenceCell& cell = cells[static_cast<size_t>(c)];
      const PixelRect box = cell.Box.Intersect(PixelRect{ 0, y0, W, y1 });
      if (box.Empty())
        continue;
      ++stats.Cells;
      for (int y = box.Y0; y < box.Y1; ++y)
        for (int x = box.X0; x < box.X1; ++x)
        {
          const size_t l = static_cast<size_t>(y - y0) * W + x;
          stats.Samples += RayIntervals(cell, c, this->Rays[l], 0.0, this->TEnd[l], this->Lists[l]);
        }
    }
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x)
      {
        const size_t l = static_cast<size_t>(y - y0) * W + x;
        std::vector<Interval>& list = this->Lists[l];
        if (list.empty())
          continue;
        std::sort(list.begin(), list.end(),
          [](const Interval& a, const Interval& b)
          { return a.A.T < b.A.T || (a.A.T == b.A.T && a.Cell < b.Cell); });
        const size_t pix = static_cast<size_t>(y) * W + x;
        const Pixel& start = frame.Color[pix];
        Accumulator acc{ start.R, start.G, start.B, start.A };
        const Ray& ray = this->Rays[l];
        double front = std::numeric_limits<double>::infinity();
        double covered = -std::numeric_limits<double>::infinity();
        for (const Interval& listed : list)
        {
          if (1.0 - acc.A < 1e-7)
            break;
          if (!(listed.B.T > covered))
            continue;
          // The part of the ray another cell covered already is not integrated again.
          Tracker tr{ cells[static_cast<size_t>(listed.Cell)], ray, 0 };
          Interval iv = listed;
          if (iv.A.T < covered)
            iv.A = tr.Between(iv.A, iv.B, covered);
          covered = iv.B.T;
          const double before = acc.A;
          this->Integrate(tr, iv, tf, settings, acc, stats);
          stats.Samples += tr.Evaluations;
          if (acc.A > before && !std::isfinite(front))
            front = -(ray.O.z + iv.A.T * ray.D.z);
        }
        frame.Color[pix] = Pixel{ static_cast<float>(acc.R), static_cast<float>(acc.G),
          static_cast<float>(acc.B), static_cast<float>(acc.A) };
        if (std::isfinite(front) && !(frame.FrontDepth[pix] < front))
          frame.FrontDepth[pix] = static_cast<float>(front);
      }
  }

private:
  struct Accumulator
  {
    double R = 0.0, G = 0.0, B = 0.0, A = 0.0;
    void Under(const Accumulator& o)
    {
      const double t = 1.0 - this->A;
      this->R += t * o.R;
      this->G += t * o.G;
      this->B += t * o.B;
      this->A += t * o.A;
    }
  };

  /// Maps points of one ray into one cell.
  struct Tracker
  {
    const ReferenceCell& Cell;
    const Ray& R;
    long long Evaluations;

    RayPoint At(double t, const glm::dvec3& seed)
    {
      ++this->Evaluations;
      RayPoint rp;
      rp.T = t;
      const glm::dvec3 x = this->R.O + t * this->R.D;
      const double tol = 1e-12 * this->Cell.Scale +
        1e-15 * std::max(std::fabs(x.x), std::max(std::fabs(x.y), std::fabs(x.z)));
      // From the seed (the previous point on the ray) clamped into the cell: for a flat piece
      // Newton converges from anywhere in the cell to any point inside it. Where it fails (a
      // point far outside), once more from the centre.
      double s = 0.0;
      for (int attempt = 0; attempt < 2; ++attempt)
      {
        glm::dvec3 p =
          attempt == 0 ? glm::clamp(seed, glm::dvec3(0.0), glm::dvec3(1.0)) : glm::dvec3(0.5);
        if (ReferenceRenderer::Invert(this->Cell.Ctrl.data(), x, tol, p, s))
        {
          rp.P = p;
          rp.S = s;
          rp.G = Outside(p);
          break;
        }
      }
      return rp;
    }

    /// Where g changes sign between a and b (one inside, one outside); the point returned has
    /// its parameters clamped to the cell and lies within CrossingTolerance of the crossing.
    RayPoint Crossing(RayPoint a, RayPoint b)
    {
      const double eps = CrossingTolerance * this->Cell.Scale;
      double ga = a.G, gb = b.G;
      int last = 0; // Illinois: +1 when a was replaced last, -1 for b
      for (int it = 0; it < 100 && b.T - a.T > eps; ++it)
      {
        double t = 0.5 * (a.T + b.T);
        if (std::isfinite(ga) && std::isfinite(gb) && ga != gb)
        {
          t = a.T + (b.T - a.T) * ga / (ga - gb);
          t = std::min(std::max(t, a.T + 0.01 * (b.T - a.T)), b.T - 0.01 * (b.T - a.T));
        }
        const RayPoint m = this->At(t, std::isfinite(a.G) ? a.P : b.P);
        if (m.Inside() == a.Inside())
        {
          a = m;
          ga = m.G;
          if (last == 1)
            gb *= 0.5;
          last = 1;
        }
        else
        {
          b = m;
          gb = m.G;
          if (last == -1)
            ga *= 0.5;
          last = -1;
        }
      }
      // The inside end, its parameter nearest a face put on that face.
      RayPoint x = a.Inside() ? a : b;
      int k = 0;
      double edge = 2.0;
      for (int i = 0; i < 3; ++i)
        for (double face : { 0.0, 1.0 })
          if (std::fabs(x.P[i] - face) < edge)
          {
            edge = std::fabs(x.P[i] - face);
            k = 2 * i + (face > 0.0 ? 1 : 0);
          }
      x.P[k / 2] = k % 2;
      x.G = 0.0;
      return x;
    }

    /// The smallest g between a and c around m (golden-section search).
    RayPoint Graze(const RayPoint& a, const RayPoint& m, const RayPoint& c)
    {
      const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
      double lo = a.T, hi = c.T;
      RayPoint best = m;
      RayPoint x1 = this->At(hi - phi * (hi - lo), m.P), x2 = this->At(lo + phi * (hi - lo), m.P);
      for (int it = 0; it < 40 && hi - lo > GrazingResolution * this->Cell.Scale; ++it)
      {
        if (x1.G < best.G)
          best = x1;
        if (x2.G < best.G)
          best = x2;
        if (best.Inside())
          break;
        if (x1.G < x2.G)
        {
          hi = x2.T;
          x2 = x1;
          x1 = this->At(hi - phi * (hi - lo), x2.P);
        }
        else
        {
          lo = x1.T;
          x1 = x2;
          x2 = this->At(lo + phi * (hi - lo), x1.P);
        }
      }
      return best;
    }

    /// The point at t between a and b, inside the cell (an interval's interior).
    RayPoint Between(const RayPoint& a, const RayPoint& b, double t)
    {
      const double f = (t - a.T) / (b.T - a.T);
      RayPoint m = this->At(t, a.P + f * (b.P - a.P));
      if (!std::isfinite(m.G)) // no solution found: the linear estimate
      {
        m.P = a.P + f * (b.P - a.P);
        m.S = a.S + f * (b.S - a.S);
      }
      return m;
    }
  };

  /// One piece a -> b composited with the transfer function at its midpoint m.
  static Accumulator Piece(const RayPoint& a, const RayPoint& m, const RayPoint& b, int axis,
    double axisScale, const TransferFunctionTable& tf, const ReferenceSettings& settings)
  {
    float c[5];
    tf.Lookup(m.S, c);
    const double exponent = settings.Opacity == OpacityMode::PerLayer
      ? c[4] * std::fabs(b.P[axis] - a.P[axis]) * axisScale / settings.Thickness
      : c[4] * (b.T - a.T) / settings.UnitDistance;
    const double alpha = -std::expm1(exponent);
    return Accumulator{ c[0] * alpha, c[1] * alpha, c[2] * alpha, alpha };
  }

  void Integrate(Tracker& tr, const Interval& iv, const TransferFunctionTable& tf,
    const ReferenceSettings& settings, Accumulator& acc, RenderStatistics& stats)
  {
    const RayPoint m = tr.Between(iv.A, iv.B, 0.5 * (iv.A.T + iv.B.T));
    const double entry = (tf.GetRangeMax() - tf.GetRangeMin()) / (tf.GetSize() - 1);
    int budget = settings.MaxPieces / 2;
    this->Refine(tr, iv.A, m, iv.B, 0, 16.0 * entry, budget, tf, settings, acc, stats);
  }

  void Refine(Tracker& tr, const RayPoint& a, const RayPoint& m, const RayPoint& b, int depth,
    double maxDataStep, int& budget, const TransferFunctionTable& tf,
    const ReferenceSettings& settings, Accumulator& acc, RenderStatistics& stats)
  {
    --budget;
    const int axis = tr.Cell.SheetAxis;
    const double scale = tr.Cell.AxisScale;
    const RayPoint q1 = tr.Between(a, m, 0.5 * (a.T + m.T));
    const RayPoint q2 = tr.Between(m, b, 0.5 * (m.T + b.T));
    const Accumulator one = Piece(a, m, b, axis, scale, tf, settings);
    Accumulator two = Piece(a, q1, m, axis, scale, tf, settings);
    two.Under(Piece(m, q2, b, axis, scale, tf, settings));
    const double err = std::max(std::max(std::fabs(one.R - two.R), std::fabs(one.G - two.G)),
      std::max(std::fabs(one.B - two.B), std::fabs(one.A - two.A)));
    // Data beyond the table's range looks up its end: only the change within the range counts.
    auto in = [&tf](double v) { return std::min(std::max(v, tf.GetRangeMin()), tf.GetRangeMax()); };
    const double dataStep =
      std::max(std::max(std::fabs(in(q1.S) - in(a.S)), std::fabs(in(m.S) - in(q1.S))),
        std::max(std::fabs(in(q2.S) - in(m.S)), std::fabs(in(b.S) - in(q2.S))));
    const double allowed = settings.Tolerance * (b.T - a.T) / settings.ReferenceLength;
    if (depth >= settings.MaxDepth || budget <= 0 || (err <= allowed && dataStep <= maxDataStep))
    {
      stats.Composited += 2;
      acc.Under(two);
      return;
    }
    this->Refine(tr, a, q1, m, depth + 1, maxDataStep, budget, tf, settings, acc, stats);
    if (1.0 - acc.A < 1e-7)
      return;
    this->Refine(tr, m, q2, b, depth + 1, maxDataStep, budget, tf, settings, acc, stats);
  }

  std::vector<std::vector<Interval>> Lists;
  std::vector<Ray> Rays;
  std::vector<double> TEnd;
};

} // namespace bv

#endif
