// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvForwardDifference.h
 * @brief Three-dimensional forward differencing of a tricubic Bezier solid (Bethel 1993,
 * eqs. 3-4, after Kaufman 1987), VTK-free core.
 *
 * The 4x4x4 difference tensor is the control tensor multiplied along each axis by B = E_h M, M
 * the cubic Bezier basis matrix (control points -> power coefficients) and E_h the forward
 * difference matrix for step h = 1/n. Stepping then costs three additions per channel per sample
 * (innermost, along u), per row (v) and per sheet (w).
 */
#ifndef bvForwardDifference_h
#define bvForwardDifference_h

#include <array>
#include <cstddef>
#include <vector>

namespace bv
{

using Matrix4 = std::array<std::array<double, 4>, 4>;

/// M: Bezier control points -> power coefficients c0 + c1 t + c2 t^2 + c3 t^3.
inline Matrix4 BezierBasisMatrix()
{
  return Matrix4{ { { 1, 0, 0, 0 }, { -3, 3, 0, 0 }, { 3, -6, 3, 0 }, { -1, 3, -3, 1 } } };
}

/// E_h: power coefficients -> forward differences f(0), Df(0), D2f(0), D3f(0) for step h.
inline Matrix4 ForwardDifferenceMatrix(double h)
{
  const double h2 = h * h, h3 = h2 * h;
  return Matrix4{ { { 1, 0, 0, 0 }, { 0, h, h2, h3 }, { 0, 0, 2 * h2, 6 * h3 },
    { 0, 0, 0, 6 * h3 } } };
}

/// B = E_h M for n steps over [0, 1] (h = 1/n).
inline Matrix4 StepMatrix(int n)
{
  const Matrix4 e = ForwardDifferenceMatrix(1.0 / n);
  const Matrix4 m = BezierBasisMatrix();
  Matrix4 b{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
    {
      double s = 0.0;
      for (int k = 0; k < 4; ++k)
        s += e[r][k] * m[k][c];
      b[r][c] = s;
    }
  return b;
}

/**
 * Forward-difference evaluator of one solid over an (nu+1) x (nv+1) x (nw+1) parameter lattice.
 * Usage: Setup(); then NextSheet() nw+1 times, each filling the sheet's (nu+1)(nv+1) samples.
 */
class ForwardDifferencer
{
public:
  /// ctrl as in bvBernstein.h (u fastest, nc channels); step counts >= 1 per axis.
  void Setup(const double* ctrl, int nc, int nu, int nv, int nw)
  {
    this->NC = nc;
    this->NU = nu;
    this->NV = nv;
    this->NW = nw;
    const Matrix4 bu = StepMatrix(nu), bv = StepMatrix(nv), bw = StepMatrix(nw);
    const size_t n = 64 * static_cast<size_t>(nc);
    // Scratch of the two first passes kept, not allocated per cell (two allocations per cell
    // showed in the profile of grids of small cells).
    this->T1.resize(n);
    this->T2.resize(n);
    this->D.resize(n);
    double* t1 = this->T1.data();
    double* t2 = this->T2.data();
    // Apply B along u, then v, then w: D[p][q][r] = sum Bu[p][a] Bv[q][b] Bw[r][c] G[a][b][c],
    // line by line (the same sums in the same order as the plain loops).
    for (int c = 0; c < 4; ++c)
      for (int b = 0; b < 4; ++b)
        ApplyAlongLine(bu, ctrl + (4 * b + 16 * c) * nc, t1 + (4 * b + 16 * c) * nc, nc, nc);
    for (int c = 0; c < 4; ++c)
      for (int p = 0; p < 4; ++p)
        ApplyAlongLine(bv, t1 + (p + 16 * c) * nc, t2 + (p + 16 * c) * nc, 4 * nc, nc);
    double* d = this->D.data();
    for (int q = 0; q < 4; ++q)
      for (int p = 0; p < 4; ++p)
        ApplyAlongLine(bw, t2 + (p + 4 * q) * nc, d + (p + 4 * q) * nc, 16 * nc, nc);
    this->Sheet.resize(16 * static_cast<size_t>(nc));
    this->Row.resize(4 * static_cast<size_t>(nc));
  }

  int GetNumberOfChannels() const { return this->NC; }
  int GetSteps(int axis) const { return axis == 0 ? this->NU : (axis == 1 ? this->NV : this->NW); }

  /**
   * Evaluates the current sheet into out[((q * (nu+1)) + p) * nc + ch] for p <= nu, q <= nv,
   * then advances the difference tensor one step along w.
   */
  void NextSheet(double* out)
  {
    const int nc = this->NC;
    double* sheet = this->Sheet.data();
    double* row = this->Row.data();
    // The sheet's 4x4 (u, v) difference table is the r = 0 layer of D.
    for (int i = 0; i < 16 * nc; ++i)
      sheet[i] = this->D[i];
    for (int q = 0; q <= this->NV; ++q)
    {
      for (int i = 0; i < 4 * nc; ++i)
        row[i] = sheet[i]; // q = 0 row of the sheet table: (p, ch)
      double* o = out + static_cast<size_t>(q) * (this->NU + 1) * nc;
      for (int p = 0; p <= this->NU; ++p)
      {
        for (int ch = 0; ch < nc; ++ch)
        {
          o[ch] = row[ch];
          row[ch] += row[nc + ch];
          row[nc + ch] += row[2 * nc + ch];
          row[2 * nc + ch] += row[3 * nc + ch];
        }
        o += nc;
      }
      // Step the sheet table along v: sheet[(p + 4q')...] for q' = 0..2 += q'+1.
      for (int p = 0; p < 4; ++p)
        for (int ch = 0; ch < nc; ++ch)
        {
          sheet[(p + 0) * nc + ch] += sheet[(p + 4) * nc + ch];
          sheet[(p + 4) * nc + ch] += sheet[(p + 8) * nc + ch];
          sheet[(p + 8) * nc + ch] += sheet[(p + 12) * nc + ch];
        }
    }
    // Step D along w.
    for (int i = 0; i < 16 * nc; ++i)
    {
      this->D[i] += this->D[16 * nc + i];
      this->D[16 * nc + i] += this->D[32 * nc + i];
      this->D[32 * nc + i] += this->D[48 * nc + i];
    }
  }

private:
  /// dst[p * stride + ch] = sum_a m[p][a] src[a * stride + ch], for ch < nc.
  static void ApplyAlongLine(const Matrix4& m, const double* src, double* dst, int stride, int nc)
  {
    for (int p = 0; p < 4; ++p)
    {
      const double m0 = m[p][0], m1 = m[p][1], m2 = m[p][2], m3 = m[p][3];
      double* o = dst + p * stride;
      for (int ch = 0; ch < nc; ++ch)
        o[ch] = m0 * src[ch] + m1 * src[stride + ch] + m2 * src[2 * stride + ch] +
          m3 * src[3 * stride + ch];
    }
  }

  int NC = 0, NU = 1, NV = 1, NW = 1;
  std::vector<double> D, Sheet, Row, T1, T2;

public:
  /// Bytes of the tables, as allocated.
  size_t MemorySize() const
  {
    return (this->D.capacity() + this->Sheet.capacity() + this->Row.capacity() +
             this->T1.capacity() + this->T2.capacity()) *
      sizeof(double);
  }
};

/**
 * Reorders a solid so that its parametric axes become (axes[0], axes[1], axes[2]) of the source,
 * each reversed where flip[i] is set: out(a, b, c) = src(...) with the new u = source axis axes[0].
 */
inline void PermuteSolid(
  const double* src, int nc, const int axes[3], const bool flip[3], double* out)
{
  // The source index of (a, b, c) is first + a s[0] + b s[1] + c s[2]: a reversed axis starts
  // at its far end and steps back (a per-cell copy: no index arithmetic per point).
  const int axisStride[3] = { 1, 4, 16 };
  int s[3], first = 0;
  for (int n = 0; n < 3; ++n)
  {
    s[n] = axisStride[axes[n]];
    if (flip[n])
    {
      first += 3 * s[n];
      s[n] = -s[n];
    }
  }
  double* o = out;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
    {
      const double* row = src + static_cast<ptrdiff_t>(first + b * s[1] + c * s[2]) * nc;
      for (int a = 0; a < 4; ++a, o += nc)
      {
        const double* p = row + static_cast<ptrdiff_t>(a * s[0]) * nc;
        for (int ch = 0; ch < nc; ++ch)
          o[ch] = p[ch];
      }
    }
}

} // namespace bv

#endif
