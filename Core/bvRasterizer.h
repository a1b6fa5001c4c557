// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvRasterizer.h
 * @brief Watertight scan conversion of micro-triangles with the pixel-centre rule (VTK-free).
 *
 * Bethel (1993, section 3) names three ways to give the samples of a sheet to pixels; rounding
 * each sample to its nearest pixel double-counts pixels along shared edges (the seams). This is
 * the third: the sheet is a mesh of micro-quads between its forward-difference vertices, each
 * split into two triangles and scan-converted with the pixel-centre rule and a top-left tie
 * rule on fixed-point (1/256 pixel) vertices with exact integer edge functions. Two triangles
 * sharing an edge then never both own a pixel centre on it, and a mesh that does not fold in
 * projection covers each pixel centre inside it exactly once.
 */
#ifndef bvRasterizer_h
#define bvRasterizer_h

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace bv
{

/// Sub-pixel resolution of the fixed-point vertices: 2^SubPixelBits per pixel.
constexpr int SubPixelBits = 8;
constexpr int64_t SubPixelScale = int64_t(1) << SubPixelBits;
/// Vertices farther than this (pixels) from the origin are rejected (integer range guard).
constexpr double MaxScreenCoordinate = double(1 << 21);

/// A projected vertex: fixed-point screen position and the attributes interpolated across it.
struct RasterVertex
{
  int64_t X = 0, Y = 0; // pixels * SubPixelScale, y up, pixel (i, j) centred at (i + .5, j + .5)
  float Depth = 0.f;    // view depth (distance along -z in eye space)
  float Value = 0.f;    // data value (or a parameter u: CellRenderer::SetParams)
  float W = 0.f;        // parametric coordinate across the sheets (or a parameter v)
  bool Valid = false;   // in front of the near plane and inside the integer range
};

/// Pixel rectangle [X0, X1) x [Y0, Y1).
struct PixelRect
{
  int X0 = 0, Y0 = 0, X1 = 0, Y1 = 0;
  bool Empty() const { return this->X1 <= this->X0 || this->Y1 <= this->Y0; }
  PixelRect Intersect(const PixelRect& o) const
  {
    return PixelRect{ std::max(this->X0, o.X0), std::max(this->Y0, o.Y0), std::min(this->X1, o.X1),
      std::min(this->Y1, o.Y1) };
  }
};

/// Sets the fixed-point position of v from screen coordinates in pixels.
inline bool SetScreenPosition(RasterVertex& v, double x, double y)
{
  if (!(std::fabs(x) < MaxScreenCoordinate && std::fabs(y) < MaxScreenCoordinate))
  {
    v.Valid = false; // also NaN
    return false;
  }
  // Round half away from zero; an inline cast instead of llround() (a libm call, 5% of a
  // frame). Any fixed rounding keeps the mesh watertight: shared vertices round alike.
  const double sx = x * SubPixelScale, sy = y * SubPixelScale;
  v.X = static_cast<int64_t>(sx + (sx >= 0.0 ? 0.5 : -0.5));
  v.Y = static_cast<int64_t>(sy + (sy >= 0.0 ? 0.5 : -0.5));
  return true;
}

namespace detail
{
inline int64_t Edge(const RasterVertex& a, const RasterVertex& b, int64_t px, int64_t py)
{
  return (b.X - a.X) * (py - a.Y) - (b.Y - a.Y) * (px - a.X);
}
/// Top-left rule for counter-clockwise triangles with y up: left edges run downwards, top
/// edges run leftwards. Opposite directions of one edge get opposite answers.
inline bool OwnsTies(const RasterVertex& a, const RasterVertex& b)
{
  const int64_t dy = b.Y - a.Y, dx = b.X - a.X;
  return dy < 0 || (dy == 0 && dx < 0);
}
/// Smallest pixel index whose centre is >= v (fixed point), and largest whose centre is <= v:
/// ceil and floor of (v - 1/2 pixel) / SubPixelScale, as arithmetic right shifts (floor
/// division by a power of two for either sign: defined so in C++20, and what GCC, Clang and
/// MSVC do before it), without the branches of dividing each sign apart.
inline int64_t FirstCentreAtOrAbove(int64_t v)
{
  return (v - SubPixelScale / 2 + (SubPixelScale - 1)) >> SubPixelBits;
}
inline int64_t LastCentreAtOrBelow(int64_t v)
{
  return (v - SubPixelScale / 2) >> SubPixelBits;
}
} // namespace detail

/**
 * Calls fragment(x, y, depth, value, w) for every pixel of rect whose centre the triangle owns.
 * Degenerate (zero-area) and invalid triangles produce nothing.
 */
template <typename Fragment>
inline void RasterizeTriangle(const RasterVertex& a, const RasterVertex& b0, const RasterVertex& c0,
  const PixelRect& rect, Fragment&& fragment)
{
  if (!a.Valid || !b0.Valid || !c0.Valid)
    return;
  int64_t area = detail::Edge(a, b0, c0.X, c0.Y);
  if (area == 0)
    return;
  const RasterVertex* b = &b0;
  const RasterVertex* c = &c0;
  if (area < 0)
  {
    std::swap(b, c);
    area = -area;
  }
  const int64_t minX = std::min({ a.X, b->X, c->X }), maxX = std::max({ a.X, b->X, c->X });
  const int64_t minY = std::min({ a.Y, b->Y, c->Y }), maxY = std::max({ a.Y, b->Y, c->Y });
  const int64_t x0 = std::max<int64_t>(detail::FirstCentreAtOrAbove(minX), rect.X0);
  const int64_t x1 = std::min<int64_t>(detail::LastCentreAtOrBelow(maxX), rect.X1 - 1);
  const int64_t y0 = std::max<int64_t>(detail::FirstCentreAtOrAbove(minY), rect.Y0);
  const int64_t y1 = std::min<int64_t>(detail::LastCentreAtOrBelow(maxY), rect.Y1 - 1);
  if (x0 > x1 || y0 > y1)
    return;
  // An edge function owns a centre where it is > 0, or = 0 on a tie edge: >= bias, bias 0 or 1
  // (the functions are integers). They step by constants along a row (exact integers).
  const int64_t bias0 = detail::OwnsTies(*b, *c) ? 0 : 1, bias1 = detail::OwnsTies(*c, a) ? 0 : 1,
                bias2 = detail::OwnsTies(a, *b) ? 0 : 1;
  const int64_t dx0 = -(c->Y - b->Y) * SubPixelScale, dx1 = -(a.Y - c->Y) * SubPixelScale,
                dx2 = -(b->Y - a.Y) * SubPixelScale;
  // ... and by constants from row to row.
  const int64_t dy0 = (c->X - b->X) * SubPixelScale, dy1 = (a.X - c->X) * SubPixelScale,
                dy2 = (b->X - a.X) * SubPixelScale;
  const double inv = 1.0 / static_cast<double>(area);
  // The attributes at barycentrics (l0, l1, l2) as a + l1 (b - a) + l2 (c - a): l0 = 1 - l1 -
  // l2, as e0 + e1 + e2 = area.
  const double d0 = a.Depth, v0 = a.Value, w0 = a.W;
  const double dd1 = b->Depth - d0, dd2 = c->Depth - d0, dv1 = b->Value - v0, dv2 = c->Value - v0,
               dw1 = b->W - w0, dw2 = c->W - w0;
  const int64_t px0 = x0 * SubPixelScale + SubPixelScale / 2;
  const int64_t py0 = y0 * SubPixelScale + SubPixelScale / 2;
  // The functions less their biases: a centre is owned where all three are >= 0, that is
  // where their bitwise or is (one sign test instead of three compares).
  int64_t r0 = detail::Edge(*b, *c, px0, py0) - bias0;
  int64_t r1 = detail::Edge(*c, a, px0, py0) - bias1;
  int64_t r2 = detail::Edge(a, *b, px0, py0) - bias2;
  for (int64_t y = y0; y <= y1; ++y, r0 += dy0, r1 += dy1, r2 += dy2)
  {
    int64_t e0 = r0, e1 = r1, e2 = r2;
    // The centres a row owns are contiguous (the triangle is convex): past them, the row ends.
    bool inside = false;
    for (int64_t x = x0; x <= x1; ++x, e0 += dx0, e1 += dx1, e2 += dx2)
    {
      if ((e0 | e1 | e2) < 0)
      {
        if (inside)
          break;
      }
      else
      {
        inside = true;
        const double l1 = static_cast<double>(e1 + bias1) * inv,
                     l2 = static_cast<double>(e2 + bias2) * inv;
        fragment(static_cast<int>(x), static_cast<int>(y),
          static_cast<float>(d0 + l1 * dd1 + l2 * dd2),
          static_cast<float>(v0 + l1 * dv1 + l2 * dv2),
          static_cast<float>(w0 + l1 * dw1 + l2 * dw2));
      }
    }
  }
}

/**
 * Scan-converts a mesh of (nu + 1) x (nv + 1) vertices (u fastest) as nu x nv quads, each split
 * along its (p, q) - (p + 1, q + 1) diagonal.
 */
template <typename Fragment>
inline void RasterizeMesh(
  const RasterVertex* verts, int nu, int nv, const PixelRect& rect, Fragment&& fragment)
{
  const int stride = nu + 1;
  for (int q = 0; q < nv; ++q)
    for (int p = 0; p < nu; ++p)
    {
      const RasterVertex& v00 = verts[q * stride + p];
      const RasterVertex& v10 = verts[q * stride + p + 1];
      const RasterVertex& v01 = verts[(q + 1) * stride + p];
      const RasterVertex& v11 = verts[(q + 1) * stride + p + 1];
      RasterizeTriangle(v00, v10, v11, rect, fragment);
      RasterizeTriangle(v00, v11, v01, rect, fragment);
    }
}

} // namespace bv

#endif
