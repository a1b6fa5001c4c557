// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvBernstein.h
 * @brief Tricubic Bezier solids: Bernstein evaluation (value and Jacobian), de Casteljau
 * subdivision along any axis and degree elevation to 3 (VTK-free core).
 *
 * A solid is a 4x4x4 tensor of control points, index a + 4b + 16c (u fastest), each with nc
 * channels (x, y, z, data...), stored contiguously: ctrl[(a + 4b + 16c) * nc + ch].
 */
#ifndef bvBernstein_h
#define bvBernstein_h

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace bv
{

/// Cubic Bernstein basis B_0..B_3 at t and its derivative.
inline void CubicBasis(double t, double b[4], double db[4])
{
  const double s = 1.0 - t;
  b[0] = s * s * s;
  b[1] = 3.0 * t * s * s;
  b[2] = 3.0 * t * t * s;
  b[3] = t * t * t;
  db[0] = -3.0 * s * s;
  db[1] = 3.0 * s * s - 6.0 * t * s;
  db[2] = 6.0 * t * s - 3.0 * t * t;
  db[3] = 3.0 * t * t;
}

/// Value of every channel of the solid at (u, v, w): out[ch].
inline void EvaluateSolid(const double* ctrl, int nc, double u, double v, double w, double* out)
{
  double bu[4], bv_[4], bw[4], d[4];
  CubicBasis(u, bu, d);
  CubicBasis(v, bv_, d);
  CubicBasis(w, bw, d);
  for (int ch = 0; ch < nc; ++ch)
    out[ch] = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
    {
      const double wbc = bv_[b] * bw[c];
      for (int a = 0; a < 4; ++a)
      {
        const double wt = bu[a] * wbc;
        const double* p = ctrl + (a + 4 * b + 16 * c) * nc;
        for (int ch = 0; ch < nc; ++ch)
          out[ch] += wt * p[ch];
      }
    }
}

/**
 * Value and parametric derivatives of every channel at (u, v, w): out[ch], du[ch], dv[ch], dw[ch].
 * For the geometric channels 0..2 the derivatives are the Jacobian's columns.
 */
inline void EvaluateSolidDerivatives(const double* ctrl, int nc, double u, double v, double w,
  double* out, double* du, double* dv, double* dw)
{
  double bu[4], bv_[4], bw[4], dbu[4], dbv[4], dbw[4];
  CubicBasis(u, bu, dbu);
  CubicBasis(v, bv_, dbv);
  CubicBasis(w, bw, dbw);
  for (int ch = 0; ch < nc; ++ch)
    out[ch] = du[ch] = dv[ch] = dw[ch] = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a)
      {
        const double* p = ctrl + (a + 4 * b + 16 * c) * nc;
        const double w0 = bu[a] * bv_[b] * bw[c];
        const double wu = dbu[a] * bv_[b] * bw[c];
        const double wv = bu[a] * dbv[b] * bw[c];
        const double ww = bu[a] * bv_[b] * dbw[c];
        for (int ch = 0; ch < nc; ++ch)
        {
          out[ch] += w0 * p[ch];
          du[ch] += wu * p[ch];
          dv[ch] += wv * p[ch];
          dw[ch] += ww * p[ch];
        }
      }
}

/// Position (channels 0..2) and Jacobian d(x,y,z)/d(u,v,w) (columns = parametric axes).
inline glm::dvec3 EvaluatePosition(
  const double* ctrl, int nc, const glm::dvec3& uvw, glm::dmat3* jacobian = nullptr)
{
  std::vector<double> o(nc), du(nc), dv(nc), dw(nc);
  EvaluateSolidDerivatives(
    ctrl, nc, uvw.x, uvw.y, uvw.z, o.data(), du.data(), dv.data(), dw.data());
  if (jacobian)
  {
    (*jacobian)[0] = glm::dvec3(du[0], du[1], du[2]);
    (*jacobian)[1] = glm::dvec3(dv[0], dv[1], dv[2]);
    (*jacobian)[2] = glm::dvec3(dw[0], dw[1], dw[2]);
  }
  return glm::dvec3(o[0], o[1], o[2]);
}

/// The strides of AxisIndex below: AxisIndex(axis, i, j, k) = i strides[0] + j strides[1] + k
/// strides[2].
inline void AxisStrides(int axis, int strides[3])
{
  strides[0] = axis == 0 ? 1 : (axis == 1 ? 4 : 16);
  strides[1] = axis == 0 ? 4 : 1;
  strides[2] = axis == 2 ? 4 : 16;
}

/// Index of control point (i, j, k) where i runs along `axis` and j, k along the others
/// (axis 0: i + 4 j + 16 k, 1: j + 4 i + 16 k, 2: j + 4 k + 16 i).
inline int AxisIndex(int axis, int i, int j, int k)
{
  int s[3];
  AxisStrides(axis, s);
  return i * s[0] + j * s[1] + k * s[2];
}

/**
 * de Casteljau subdivision of one cubic at parameter t: `lower` covers [0, t] and `upper`
 * [t, 1], each reparametrised to [0, 1]. p may alias neither output.
 */
inline void SplitCubic(const double p[4], double t, double lower[4], double upper[4])
{
  const double p01 = p[0] + t * (p[1] - p[0]);
  const double p12 = p[1] + t * (p[2] - p[1]);
  const double p23 = p[2] + t * (p[3] - p[2]);
  const double p012 = p01 + t * (p12 - p01);
  const double p123 = p12 + t * (p23 - p12);
  const double mid = p012 + t * (p123 - p012);
  lower[0] = p[0];
  lower[1] = p01;
  lower[2] = p012;
  lower[3] = mid;
  upper[0] = mid;
  upper[1] = p123;
  upper[2] = p23;
  upper[3] = p[3];
}

/**
 * de Casteljau subdivision of the solid along `axis` (0 = u, 1 = v, 2 = w) at parameter t:
 * `lower` covers [0, t] and `upper` [t, 1] of that axis, each reparametrised to [0, 1].
 */
inline void SubdivideSolid(
  const double* ctrl, int nc, int axis, double t, double* lower, double* upper)
{
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int ch = 0; ch < nc; ++ch)
      {
        double p[4], lo[4], hi[4];
        for (int i = 0; i < 4; ++i)
          p[i] = ctrl[AxisIndex(axis, i, j, k) * nc + ch];
        SplitCubic(p, t, lo, hi);
        for (int i = 0; i < 4; ++i)
        {
          lower[AxisIndex(axis, i, j, k) * nc + ch] = lo[i];
          upper[AxisIndex(axis, i, j, k) * nc + ch] = hi[i];
        }
      }
}

/// Degree elevation of one Bezier curve of degree 1 or 2 (or 3: copy) to degree 3. Times 1/3
/// rather than divided by 3 (within an ulp of it, as the Catmull-Rom segments): a trilinear
/// cell takes 224 of them.
inline void ElevateToCubic(const double* p, int degree, double out[4])
{
  constexpr double Third = 1.0 / 3.0;
  switch (degree)
  {
    case 0:
      out[0] = out[1] = out[2] = out[3] = p[0];
      break;
    case 1: // points at 1/3 and 2/3 of the chord
      out[0] = p[0];
      out[1] = (2.0 * p[0] + p[1]) * Third;
      out[2] = (p[0] + 2.0 * p[1]) * Third;
      out[3] = p[1];
      break;
    case 2:
      out[0] = p[0];
      out[1] = (p[0] + 2.0 * p[1]) * Third;
      out[2] = (2.0 * p[1] + p[2]) * Third;
      out[3] = p[2];
      break;
    default:
      for (int i = 0; i < 4; ++i)
        out[i] = p[i];
  }
}

/**
 * Elevates a Bezier solid of degrees (di, dj, dk), each 1..3, with control points in tensor
 * order src[(a + (di+1) b + (di+1)(dj+1) c) * nc + ch], to the 4x4x4 tricubic tensor `out`.
 */
inline void ElevateSolidToCubic(const double* src, const int degree[3], int nc, double* out)
{
  const int n0 = degree[0] + 1, n1 = degree[1] + 1, n2 = degree[2] + 1;
  // One channel at a time, so its scratch fits on the stack (heap vectors of all channels
  // cost two allocations per cell, a trilinear cell's most).
  double t1[64], t2[64], p[4], r[4];
  for (int ch = 0; ch < nc; ++ch)
  {
    for (int c = 0; c < n2; ++c)
      for (int b = 0; b < n1; ++b)
      {
        for (int a = 0; a < n0; ++a)
          p[a] = src[(a + n0 * b + n0 * n1 * c) * nc + ch];
        ElevateToCubic(p, degree[0], r);
        for (int a = 0; a < 4; ++a)
          t1[a + 4 * b + 4 * n1 * c] = r[a];
      }
    for (int c = 0; c < n2; ++c)
      for (int a = 0; a < 4; ++a)
      {
        for (int b = 0; b < n1; ++b)
          p[b] = t1[a + 4 * b + 4 * n1 * c];
        ElevateToCubic(p, degree[1], r);
        for (int b = 0; b < 4; ++b)
          t2[a + 4 * b + 16 * c] = r[b];
      }
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a)
      {
        for (int c = 0; c < n2; ++c)
          p[c] = t2[a + 4 * b + 16 * c];
        ElevateToCubic(p, degree[2], r);
        for (int c = 0; c < 4; ++c)
          out[(a + 4 * b + 16 * c) * nc + ch] = r[c];
      }
  }
}

/**
 * Trilinear cell as a degree-elevated tricubic: corners[(a + 2b + 4c) * nc + ch], a, b, c in {0,1}.
 * The result evaluates exactly to trilinear interpolation of the corners.
 */
inline void TrilinearToCubic(const double* corners, int nc, double* out)
{
  if (nc != 4)
  {
    const int deg[3] = { 1, 1, 1 };
    ElevateSolidToCubic(corners, deg, nc, out);
    return;
  }
  // Four channels (the mapper's x, y, z, data): ElevateSolidToCubic's three passes with their
  // degree and channel count known, all channels at once (the same operations on the same
  // values, so the same bits; the general passes cost a 128^3 trilinear frame 6%).
  constexpr double Third = 1.0 / 3.0;
  auto elevate = [](const double* p0, const double* p1, double* r, int stride)
  {
    for (int ch = 0; ch < 4; ++ch)
    {
      r[ch] = p0[ch];
      r[stride + ch] = (2.0 * p0[ch] + p1[ch]) * Third;
      r[2 * stride + ch] = (p0[ch] + 2.0 * p1[ch]) * Third;
      r[3 * stride + ch] = p1[ch];
    }
  };
  double t1[4 * 2 * 2 * 4], t2[4 * 4 * 2 * 4]; // (a + 4 b + 8 c), (a + 4 b + 16 c) x 4 channels
  for (int c = 0; c < 2; ++c)
    for (int b = 0; b < 2; ++b)
    {
      const double* p0 = corners + 4 * (2 * b + 4 * c);
      elevate(p0, p0 + 4, t1 + 4 * (4 * b + 8 * c), 4);
    }
  for (int c = 0; c < 2; ++c)
    for (int a = 0; a < 4; ++a)
    {
      const double* p0 = t1 + 4 * (a + 8 * c);
      elevate(p0, p0 + 16, t2 + 4 * (a + 16 * c), 16);
    }
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a)
    {
      const double* p0 = t2 + 4 * (a + 4 * b);
      elevate(p0, p0 + 64, out + 4 * (a + 4 * b), 64);
    }
}

/**
 * One channel of a bicubic Bezier patch in the power basis, for evaluation at many points:
 * Set takes its 16 Bernstein coefficients c[a + 4 b] (a along u), At evaluates
 * sum c[a + 4 b] B_a(u) B_b(v) by Horner's rule in u for each power of v, then in v (15
 * multiply-adds). The change of basis is exact in exact arithmetic (B_0..B_3 in powers of t:
 * 1, 3 (c1 - c0), 3 (c0 - 2 c1 + c2), c3 - c0 + 3 (c1 - c2)); in floating point the values agree
 * with the Bernstein form within a few ulps of the coefficients' magnitude on [0, 1]^2.
 */
struct CubicPatchPowers
{
  double P[16]; ///< coefficient of u^i v^j at i + 4 j

  void Set(const double c[16])
  {
    double q[16]; // powers of u, Bernstein in v
    for (int b = 0; b < 4; ++b)
      ToPowers(c + 4 * b, 1, q + 4 * b, 1);
    for (int i = 0; i < 4; ++i)
      ToPowers(q + i, 4, this->P + i, 4);
  }

  double At(double u, double v) const
  {
    const double* p = this->P;
    const double r0 = ((p[3] * u + p[2]) * u + p[1]) * u + p[0];
    const double r1 = ((p[7] * u + p[6]) * u + p[5]) * u + p[4];
    const double r2 = ((p[11] * u + p[10]) * u + p[9]) * u + p[8];
    const double r3 = ((p[15] * u + p[14]) * u + p[13]) * u + p[12];
    return ((r3 * v + r2) * v + r1) * v + r0;
  }

private:
  static void ToPowers(const double* c, int sc, double* p, int sp)
  {
    const double c0 = c[0], c1 = c[sc], c2 = c[2 * sc], c3 = c[3 * sc];
    p[0] = c0;
    p[sp] = 3.0 * (c1 - c0);
    p[2 * sp] = 3.0 * ((c0 + c2) - 2.0 * c1);
    p[3 * sp] = (c3 - c0) + 3.0 * (c1 - c2);
  }
};

} // namespace bv

#endif
