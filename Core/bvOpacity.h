// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvOpacity.h
 * @brief Opacity corrections (Bethel 1993 section 2.3-2.4, and VTK's unit-distance convention)
 * and front-to-back compositing of premultiplied RGBA (VTK-free core).
 */
#ifndef bvOpacity_h
#define bvOpacity_h

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace bv
{

/// Opacity at which a pixel counts as saturated (early ray termination).
constexpr float EarlyTerminationOpacity = 0.99f;

/// eq. 7: phi(alpha) = -ln(1 - alpha).
inline double Phi(double alpha)
{
  return -std::log1p(-std::min(alpha, 1.0));
}

/// eq. 8: opacity of one of n uniform layers so that n of them composite to alpha.
inline double LayerOpacity(double alpha, double n)
{
  if (alpha >= 1.0)
    return 1.0;
  if (alpha <= 0.0)
    return 0.0;
  return -std::expm1(-Phi(alpha) / n);
}

/// eq. 6 iterated n times: the opacity of n layers of alpha composited front to back.
inline double CompositeLayers(double alpha, int n)
{
  double o = 0.0;
  for (int i = 0; i < n; ++i)
    o = (1.0 - o) * alpha + o;
  return o;
}

/// Section 2.4: the volume's "thickness" N = gamma * ln(m), m the smallest cell count of i, j, k.
/// Never below a small positive floor, so a one-cell-thick volume stays finite.
inline double NonLinearThickness(double gamma, int m)
{
  return std::max(gamma * std::log(static_cast<double>(std::max(m, 1))), 1e-3);
}

/// VTK's convention: opacity alpha per unit distance u becomes 1 - (1 - alpha)^(ds/u) over ds.
inline double PhysicalOpacity(double alpha, double ds, double unitDistance)
{
  if (alpha >= 1.0)
    return ds > 0.0 ? 1.0 : 0.0;
  if (alpha <= 0.0 || ds <= 0.0)
    return 0.0;
  return -std::expm1(std::log1p(-alpha) * (ds / unitDistance));
}

/**
 * The sum over i = 0..7 of x^i / (i + 1)!, so that e^x - 1 is about x times it for small x: by
 * Estrin's scheme (pairs, then pairs of pairs), whose products are independent, where Horner's
 * rule was a chain of eight dependent multiply-adds (the opacity of every ray segment waited on
 * it: 8% of a combustor frame).
 */
inline double ExpMinusOneOverX(double x)
{
  const double x2 = x * x, x4 = x2 * x2;
  const double a = 1.0 + x * (1.0 / 2), b = 1.0 / 6 + x * (1.0 / 24);
  const double c = 1.0 / 120 + x * (1.0 / 720), d = 1.0 / 5040 + x * (1.0 / 40320);
  return (a + x2 * b) + x4 * (c + x2 * d);
}

/**
 * 1 - e^x for x <= 0 (the opacity of a segment of optical depth -x), inline, to about 1e-9
 * relative (the opacity is composited in float; std::expm1 is a libm call, 4% of a frame):
 * Taylor to x^8 where x > -1/4, else 1 - 2^k e^r with x = k ln 2 + r, |r| <= ln 2 / 2 (Taylor
 * to r^8); 1 below -40 (e^-40 is below a float's resolution of 1); NaN stays NaN.
 */
inline double OneMinusExp(double x)
{
  if (x > -0.25)
    return -x * ExpMinusOneOverX(x);
  if (!(x > -40.0))
    return x != x ? x : 1.0;
  // k = round(x / ln 2) in [-58, 0] (floor by truncation, without a libm call), 2^k from its
  // bits; ln 2 in two parts (Cody-Waite) keeps r exact to the last bits.
  const double t = x * 1.4426950408889634 + 0.5;
  int k = static_cast<int>(t);
  k -= k > t ? 1 : 0;
  const double r = (x - k * 0.693147180369123816490) - k * 1.90821492927058770002e-10;
  const double p = 1.0 + r * ExpMinusOneOverX(r);
  const uint64_t bits = static_cast<uint64_t>(1023 + k) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof(scale));
  return 1.0 - p * scale;
}

/**
 * Precomputed eq. 8: table[n - 1][i] = LayerOpacity(i / (size - 1), n * thickness) for layer
 * counts 1..maxLayers. thickness = 1 gives the paper's per-voxel correction; thickness = N from
 * NonLinearThickness adds its non-linear transfer function on top.
 */
class LayerOpacityTable
{
public:
  void Build(int size, int maxLayers, double thickness)
  {
    this->Size = std::max(size, 2);
    this->MaxLayers = std::max(maxLayers, 1);
    this->Table.resize(static_cast<size_t>(this->Size) * this->MaxLayers);
    for (int n = 1; n <= this->MaxLayers; ++n)
      for (int i = 0; i < this->Size; ++i)
        this->Table[static_cast<size_t>(n - 1) * this->Size + i] = static_cast<float>(
          LayerOpacity(static_cast<double>(i) / (this->Size - 1), n * thickness));
  }
  /// Nearest-entry lookup; layer counts beyond the table clamp to its last row.
  float Lookup(double alpha, int layers) const
  {
    if (this->Table.empty())
      return 0.f;
    const int n = std::min(std::max(layers, 1), this->MaxLayers);
    const double a = alpha > 0.0 ? std::min(alpha, 1.0) : 0.0; // NaN -> 0
    const int i = static_cast<int>(a * (this->Size - 1) + 0.5);
    return this->Table[static_cast<size_t>(n - 1) * this->Size + i];
  }
  int GetSize() const { return this->Size; }
  int GetMaxLayers() const { return this->MaxLayers; }

private:
  int Size = 0, MaxLayers = 0;
  std::vector<float> Table;
};

/// Premultiplied RGBA accumulator of one pixel, composited front to back.
struct Pixel
{
  float R = 0.f, G = 0.f, B = 0.f, A = 0.f;
  bool Saturated() const { return this->A >= EarlyTerminationOpacity; }
};

/// Front to back "under" operator for a sample of straight colour (r, g, b) and opacity alpha.
inline void CompositeUnder(Pixel& p, float r, float g, float b, float alpha)
{
  const float t = (1.f - p.A) * alpha;
  p.R += t * r;
  p.G += t * g;
  p.B += t * b;
  p.A += t;
}

} // namespace bv

#endif
