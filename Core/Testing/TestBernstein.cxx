// SPDX-License-Identifier: BSD-3-Clause
// Exact properties of Bernstein evaluation, de Casteljau subdivision and degree elevation.
#include "bvBernstein.h"
#include "bvTestUtilities.h"

#include <vector>

namespace
{
std::vector<double> RandomSolid(int nc)
{
  std::vector<double> c(64 * nc);
  for (auto& x : c)
    x = bvtest::Uniform(-1, 1);
  return c;
}

// The Jacobian equals central finite differences of the position.
void TestJacobian()
{
  const auto ctrl = RandomSolid(4);
  for (int t = 0; t < 50; ++t)
  {
    const glm::dvec3 p(bvtest::Uniform(0, 1), bvtest::Uniform(0, 1), bvtest::Uniform(0, 1));
    glm::dmat3 jac;
    bv::EvaluatePosition(ctrl.data(), 4, p, &jac);
    const double h = 1e-6;
    for (int axis = 0; axis < 3; ++axis)
    {
      glm::dvec3 a = p, b = p;
      a[axis] -= h;
      b[axis] += h;
      const glm::dvec3 fd =
        (bv::EvaluatePosition(ctrl.data(), 4, b) - bv::EvaluatePosition(ctrl.data(), 4, a)) /
        (2 * h);
      for (int r = 0; r < 3; ++r)
        BV_CHECK_NEAR(jac[axis][r], fd[r], 1e-7, "Jacobian column");
    }
  }
  // Corners interpolate the corner control points (end-point property).
  double o[4];
  bv::EvaluateSolid(ctrl.data(), 4, 1, 0, 1, o);
  for (int ch = 0; ch < 4; ++ch)
    BV_CHECK_NEAR(o[ch], ctrl[(3 + 16 * 3) * 4 + ch], 1e-15, "corner");
  // Partition of unity: a constant solid evaluates to the constant.
  std::vector<double> k(64, 2.5);
  bv::EvaluateSolid(k.data(), 1, 0.3, 0.6, 0.9, o);
  BV_CHECK_NEAR(o[0], 2.5, 1e-14, "partition of unity");
}

// Both halves of a subdivision evaluate exactly like the parent, along every axis.
void TestSubdivision()
{
  const int nc = 2;
  const auto ctrl = RandomSolid(nc);
  std::vector<double> lo(64 * nc), hi(64 * nc);
  for (int axis = 0; axis < 3; ++axis)
    for (double t : { 0.5, 0.3 })
    {
      bv::SubdivideSolid(ctrl.data(), nc, axis, t, lo.data(), hi.data());
      for (int s = 0; s < 40; ++s)
      {
        double p[3] = { bvtest::Uniform(0, 1), bvtest::Uniform(0, 1), bvtest::Uniform(0, 1) };
        double q[3] = { p[0], p[1], p[2] };
        double r[3] = { p[0], p[1], p[2] };
        q[axis] = p[axis] * t;             // parent parameter of lo(p)
        r[axis] = t + p[axis] * (1.0 - t); // parent parameter of hi(p)
        double a[2], b[2], pa[2], pb[2];
        bv::EvaluateSolid(lo.data(), nc, p[0], p[1], p[2], a);
        bv::EvaluateSolid(ctrl.data(), nc, q[0], q[1], q[2], pa);
        bv::EvaluateSolid(hi.data(), nc, p[0], p[1], p[2], b);
        bv::EvaluateSolid(ctrl.data(), nc, r[0], r[1], r[2], pb);
        for (int ch = 0; ch < nc; ++ch)
        {
          BV_CHECK_NEAR(a[ch], pa[ch], 1e-14, "lower half");
          BV_CHECK_NEAR(b[ch], pb[ch], 1e-14, "upper half");
        }
      }
    }
}

// A trilinear cell elevated to cubic evaluates exactly to trilinear interpolation.
void TestTrilinearElevation()
{
  const int nc = 3;
  double corners[8 * nc];
  for (auto& c : corners)
    c = bvtest::Uniform(-3, 3);
  std::vector<double> cubic(64 * nc);
  bv::TrilinearToCubic(corners, nc, cubic.data());
  for (int s = 0; s < 100; ++s)
  {
    const double u = bvtest::Uniform(0, 1), v = bvtest::Uniform(0, 1), w = bvtest::Uniform(0, 1);
    double o[nc];
    bv::EvaluateSolid(cubic.data(), nc, u, v, w, o);
    for (int ch = 0; ch < nc; ++ch)
    {
      double e = 0.0;
      for (int c = 0; c < 2; ++c)
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a)
            e += (a ? u : 1 - u) * (b ? v : 1 - v) * (c ? w : 1 - w) *
              corners[(a + 2 * b + 4 * c) * nc + ch];
      BV_CHECK_NEAR(o[ch], e, 1e-14, "trilinear");
    }
  }
  // Four channels take an unrolled path: the general elevation's values bit for bit.
  {
    double c4[8 * 4];
    for (auto& c : c4)
      c = bvtest::Uniform(-3, 3);
    std::vector<double> fast(64 * 4), general(64 * 4);
    bv::TrilinearToCubic(c4, 4, fast.data());
    const int ones[3] = { 1, 1, 1 };
    bv::ElevateSolidToCubic(c4, ones, 4, general.data());
    BV_CHECK(fast == general, "four-channel trilinear elevation = the general one, bit for bit");
  }
  // Mixed degrees (2, 1, 3) elevate exactly too: compare with direct Bernstein evaluation.
  const int deg[3] = { 2, 1, 3 };
  std::vector<double> src(3 * 2 * 4);
  for (auto& x : src)
    x = bvtest::Uniform(-1, 1);
  std::vector<double> out(64);
  bv::ElevateSolidToCubic(src.data(), deg, 1, out.data());
  const double u = 0.37, v = 0.81, w = 0.12;
  const double bu[3] = { (1 - u) * (1 - u), 2 * u * (1 - u), u * u };
  const double bvv[2] = { 1 - v, v };
  double bw[4], d[4];
  bv::CubicBasis(w, bw, d);
  double e = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 3; ++a)
        e += bu[a] * bvv[b] * bw[c] * src[a + 3 * b + 6 * c];
  double o;
  bv::EvaluateSolid(out.data(), 1, u, v, w, &o);
  BV_CHECK_NEAR(o, e, 1e-14, "mixed-degree elevation");
}
// The power basis of a bicubic patch (CubicPatchPowers) evaluates as its Bernstein form, at
// the corners to the coefficients themselves, and a linear function of u and v exactly.
void TestPatchPowers()
{
  for (int trial = 0; trial < 50; ++trial)
  {
    double c[16];
    for (double& x : c)
      x = bvtest::Uniform(-1, 1);
    bv::CubicPatchPowers p;
    p.Set(c);
    for (int s = 0; s < 40; ++s)
    {
      const double u = bvtest::Uniform(0, 1), v = bvtest::Uniform(0, 1);
      double bu[4], bvv[4], du[4], dv[4];
      bv::CubicBasis(u, bu, du);
      bv::CubicBasis(v, bvv, dv);
      double e = 0.0;
      for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a)
          e += bu[a] * bvv[b] * c[a + 4 * b];
      BV_CHECK_NEAR(p.At(u, v), e, 1e-13, "patch in powers");
    }
    BV_CHECK_NEAR(p.At(0, 0), c[0], 1e-15, "patch corner 00");
    BV_CHECK_NEAR(p.At(1, 0), c[3], 1e-14, "patch corner 10");
    BV_CHECK_NEAR(p.At(0, 1), c[12], 1e-14, "patch corner 01");
    BV_CHECK_NEAR(p.At(1, 1), c[15], 1e-13, "patch corner 11");
  }
  // f = 2 + 3 u - 5 v: Bernstein coefficients 2 + 3 a / 3 - 5 b / 3.
  double c[16];
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a)
      c[a + 4 * b] = 2.0 + a - 5.0 * b / 3.0;
  bv::CubicPatchPowers p;
  p.Set(c);
  for (int s = 0; s <= 8; ++s)
  {
    const double u = s / 8.0, v = 1.0 - s / 16.0;
    BV_CHECK_NEAR(p.At(u, v), 2.0 + 3.0 * u - 5.0 * v, 1e-14, "linear patch");
  }
}
} // namespace

int main()
{
  TestJacobian();
  TestSubdivision();
  TestTrilinearElevation();
  TestPatchPowers();
  return BV_TEST_RESULT();
}
