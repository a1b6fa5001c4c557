// SPDX-License-Identifier: BSD-3-Clause
// Exact properties of the separable Catmull-Rom -> Bezier operator (bvCatmullRom.h).
#include "bvBernstein.h"
#include "bvCatmullRom.h"
#include "bvTestUtilities.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

namespace
{
using NodeFn = std::function<double(int, int, int, int)>;

// A strongly warped grid: x = i + 0.3 sin(j) ..., used for geometry channels.
double Warped(int i, int j, int k, int ch)
{
  switch (ch)
  {
    case 0:
      return i + 0.3 * std::sin(1.3 * j) + 0.1 * k * k;
    case 1:
      return 0.8 * j + 0.25 * std::cos(0.7 * i + k) + 0.05 * i * j;
    default:
      return 1.2 * k + 0.2 * std::sin(i + 0.5 * j);
  }
}

bool Cell(const int dims[3], int ci, int cj, int ck, int nc, double beta, const NodeFn& f,
  std::vector<double>& out, const uint8_t* limit = nullptr,
  const std::function<bool(int, int, int)>& ok = nullptr)
{
  std::vector<double> scratch;
  out.resize(64 * static_cast<size_t>(nc));
  auto okFn = [&](int i, int j, int k) { return ok ? ok(i, j, k) : true; };
  return bv::GridCellControlPoints(dims, ci, cj, ck, nc, beta, limit, f, okFn, out.data(), scratch);
}

// 1. An affine function of position is reproduced everywhere, boundary cells included.
void TestAffineInPosition()
{
  const int dims[3] = { 5, 4, 3 };
  const double c[4] = { 0.7, -1.9, 2.3, 0.4 };
  NodeFn f = [&](int i, int j, int k, int ch)
  {
    if (ch < 3)
      return Warped(i, j, k, ch);
    return c[0] * Warped(i, j, k, 0) + c[1] * Warped(i, j, k, 1) + c[2] * Warped(i, j, k, 2) + c[3];
  };
  for (double beta : { 1.0, 0.5, 1.7 })
    for (int ck = 0; ck < dims[2] - 1; ++ck)
      for (int cj = 0; cj < dims[1] - 1; ++cj)
        for (int ci = 0; ci < dims[0] - 1; ++ci)
        {
          std::vector<double> ctrl;
          BV_CHECK(Cell(dims, ci, cj, ck, 4, beta, f, ctrl), "cell rejected");
          for (int s = 0; s < 20; ++s)
          {
            double o[4];
            bv::EvaluateSolid(ctrl.data(), 4, bvtest::Uniform(0, 1), bvtest::Uniform(0, 1),
              bvtest::Uniform(0, 1), o);
            const double expect = c[0] * o[0] + c[1] * o[1] + c[2] * o[2] + c[3];
            BV_CHECK_NEAR(o[3], expect, 1e-12 * (1 + std::fabs(expect)), "affine data");
          }
        }
  // Affine grid in the index with beta = 1: the map itself is affine, boundary cells too.
  NodeFn g = [](int i, int j, int k, int ch)
  {
    const double a[3][4] = { { 1, 0.2, -0.3, 5 }, { 0.1, 2, 0.4, -1 }, { -0.2, 0.3, 0.9, 2 } };
    return a[ch][0] * i + a[ch][1] * j + a[ch][2] * k + a[ch][3];
  };
  for (int ci = 0; ci < dims[0] - 1; ++ci)
  {
    std::vector<double> ctrl;
    Cell(dims, ci, 0, dims[2] - 2, 3, 1.0, g, ctrl);
    const double u = bvtest::Uniform(0, 1), v = bvtest::Uniform(0, 1), w = bvtest::Uniform(0, 1);
    double o[3];
    bv::EvaluateSolid(ctrl.data(), 3, u, v, w, o);
    for (int ch = 0; ch < 3; ++ch)
      BV_CHECK_NEAR(o[ch],
        g(0, 0, 0, ch) + (g(1, 0, 0, ch) - g(0, 0, 0, ch)) * (ci + u) +
          (g(0, 1, 0, ch) - g(0, 0, 0, ch)) * v +
          (g(0, 0, 1, ch) - g(0, 0, 0, ch)) * (dims[2] - 2 + w),
        1e-12, "affine map");
  }
}

// 2. A (tensor) quadratic in the index is reproduced in interior segments for beta = 1.
void TestQuadraticInterior()
{
  const int dims[3] = { 6, 6, 6 };
  auto q = [](double i, double j, double k)
  {
    return 0.5 * i * i - 1.5 * j * j + 0.25 * k * k + i * j - 2 * j * k + 0.75 * i * k + 3 * i - j +
      2 + 0.1 * i * i * j * j * k * k;
  };
  NodeFn f = [&](int i, int j, int k, int) { return q(i, j, k); };
  for (int ck = 1; ck < dims[2] - 2; ++ck)
    for (int cj = 1; cj < dims[1] - 2; ++cj)
      for (int ci = 1; ci < dims[0] - 2; ++ci)
      {
        std::vector<double> ctrl;
        Cell(dims, ci, cj, ck, 1, 1.0, f, ctrl);
        for (int s = 0; s < 10; ++s)
        {
          const double u = bvtest::Uniform(0, 1), v = bvtest::Uniform(0, 1),
                       w = bvtest::Uniform(0, 1);
          double o;
          bv::EvaluateSolid(ctrl.data(), 1, u, v, w, &o);
          const double e = q(ci + u, cj + v, ck + w);
          BV_CHECK_NEAR(o, e, 1e-11 * (1 + std::fabs(e)), "quadratic");
        }
      }
  // In 1-D the one-sided second-order boundary tangent reproduces quadratics at the ends too.
  const double v4[4] = { 0.0, 4.0, 1.0, 0.0 }; // P_{-1} missing: P0 = 4, P1 = 1, P2 = 0 -> (t-2)^2
  double out[4];
  bv::SegmentBezier(v4, false, true, 1.0, false, out);
  double b[4], db[4];
  bv::CubicBasis(0.3, b, db);
  const double val = b[0] * out[0] + b[1] * out[1] + b[2] * out[2] + b[3] * out[3];
  BV_CHECK_NEAR(val, (0.3 - 2) * (0.3 - 2), 1e-14, "boundary quadratic");
}

// 3. C1: values and first derivatives agree across shared faces at random face points.
void TestC1AcrossFaces()
{
  const int dims[3] = { 5, 5, 5 };
  std::vector<double> rnd(dims[0] * dims[1] * dims[2] * 4);
  for (auto& r : rnd)
    r = bvtest::Uniform(-1, 1);
  NodeFn f = [&](int i, int j, int k, int ch)
  {
    return (ch < 3 ? Warped(i, j, k, ch) : 0.0) +
      rnd[((i + dims[0] * (j + dims[1] * k)) * 4) + ch] * (ch < 3 ? 0.2 : 1.0);
  };
  for (double beta : { 1.0, 0.6 })
    for (int axis = 0; axis < 3; ++axis)
      for (int t = 0; t < 30; ++t)
      {
        int c0[3] = { static_cast<int>(bvtest::Uniform(0, 4)),
          static_cast<int>(bvtest::Uniform(0, 4)), static_cast<int>(bvtest::Uniform(0, 4)) };
        c0[axis] = std::min(c0[axis], dims[axis] - 3);
        int c1[3] = { c0[0], c0[1], c0[2] };
        c1[axis] += 1;
        std::vector<double> a, b;
        Cell(dims, c0[0], c0[1], c0[2], 4, beta, f, a);
        Cell(dims, c1[0], c1[1], c1[2], 4, beta, f, b);
        double pa[3] = { bvtest::Uniform(0, 1), bvtest::Uniform(0, 1), bvtest::Uniform(0, 1) };
        double pb[3] = { pa[0], pa[1], pa[2] };
        pa[axis] = 1.0;
        pb[axis] = 0.0;
        double oa[4], ua[4], va[4], wa[4], ob[4], ub[4], vb[4], wb[4];
        bv::EvaluateSolidDerivatives(a.data(), 4, pa[0], pa[1], pa[2], oa, ua, va, wa);
        bv::EvaluateSolidDerivatives(b.data(), 4, pb[0], pb[1], pb[2], ob, ub, vb, wb);
        for (int ch = 0; ch < 4; ++ch)
        {
          BV_CHECK_NEAR(oa[ch], ob[ch], 1e-12, "C0 across face");
          BV_CHECK_NEAR(ua[ch], ub[ch], 1e-11, "du across face");
          BV_CHECK_NEAR(va[ch], vb[ch], 1e-11, "dv across face");
          BV_CHECK_NEAR(wa[ch], wb[ch], 1e-11, "dw across face");
        }
      }
}

// 4. The separable result equals the paper's explicit face and interior formulas.
void TestPaperFormulas()
{
  const int dims[3] = { 4, 4, 4 };
  std::vector<double> rnd(64);
  for (auto& r : rnd)
    r = bvtest::Uniform(-2, 2);
  auto P = [&](int i, int j, int k) { return rnd[i + 4 * j + 16 * k]; };
  NodeFn f = [&](int i, int j, int k, int) { return P(i, j, k); };
  const double beta = 0.8;
  std::vector<double> ctrl;
  Cell(dims, 1, 1, 1, 1, beta, f, ctrl);
  const int i = 1, j = 1, k = 1; // corner (0,0,0) of the cell sits on node (1,1,1)
  const double du = beta / 6 * (P(i + 1, j, k) - P(i - 1, j, k));
  const double dv = beta / 6 * (P(i, j + 1, k) - P(i, j - 1, k));
  const double dw = beta / 6 * (P(i, j, k + 1) - P(i, j, k - 1));
  // d2f/dudv, with the sign of the paper's last term corrected.
  const double duv = beta * beta / 36 *
    (P(i + 1, j + 1, k) - P(i - 1, j + 1, k) - P(i + 1, j - 1, k) + P(i - 1, j - 1, k));
  const double duw = beta * beta / 36 *
    (P(i + 1, j, k + 1) - P(i - 1, j, k + 1) - P(i + 1, j, k - 1) + P(i - 1, j, k - 1));
  const double dvw = beta * beta / 36 *
    (P(i, j + 1, k + 1) - P(i, j - 1, k + 1) - P(i, j + 1, k - 1) + P(i, j - 1, k - 1));
  double duvw = 0.0;
  for (int l = -1; l <= 1; l += 2)
    for (int m = -1; m <= 1; m += 2)
      for (int n = -1; n <= 1; n += 2)
        duvw += l * m * n * P(i + l, j + m, k + n);
  duvw *= beta * beta * beta / 216;
  BV_CHECK_NEAR(ctrl[1 + 4 * 1 + 16 * 0], P(i, j, k) + du + dv + duv, 1e-13, "face point B110");
  BV_CHECK_NEAR(ctrl[1 + 4 * 0 + 16 * 1], P(i, j, k) + du + dw + duw, 1e-13, "face point B101");
  BV_CHECK_NEAR(ctrl[1 + 4 * 1 + 16 * 1], P(i, j, k) + du + dv + dw + duv + duw + dvw + duvw, 1e-13,
    "interior point B111");
  // Interior point next to corner (1,1,1) of the cell (node (2,2,2)), with negative tangents.
  const int I = 2;
  const double eu = -beta / 6 * (P(I + 1, I, I) - P(I - 1, I, I));
  const double ev = -beta / 6 * (P(I, I + 1, I) - P(I, I - 1, I));
  const double euv = beta * beta / 36 *
    (P(I + 1, I + 1, I) - P(I - 1, I + 1, I) - P(I + 1, I - 1, I) + P(I - 1, I - 1, I));
  BV_CHECK_NEAR(ctrl[2 + 4 * 2 + 16 * 3], P(I, I, I) + eu + ev + euv, 1e-13, "face point B223");
}

// Shared control points are computed identically (bitwise) by every cell that holds them, and
// blanked nodes are never reached.
void TestSharingAndBlanking()
{
  const int dims[3] = { 6, 5, 4 };
  NodeFn f = [](int i, int j, int k, int ch) { return Warped(i, j, k, ch); };
  auto ok = [](int i, int j, int k) { return !(i == 4 && j == 2 && k == 1); };
  NodeFn poisoned = [&](int i, int j, int k, int ch)
  { return ok(i, j, k) ? f(i, j, k, ch) : std::nan(""); };
  for (int ck = 0; ck < dims[2] - 1; ++ck)
    for (int cj = 0; cj < dims[1] - 1; ++cj)
      for (int ci = 0; ci + 1 < dims[0] - 1; ++ci)
      {
        std::vector<double> a, b;
        const bool oka = Cell(dims, ci, cj, ck, 3, 1.0, poisoned, a, nullptr, ok);
        const bool okb = Cell(dims, ci + 1, cj, ck, 3, 1.0, poisoned, b, nullptr, ok);
        if (oka)
          for (double x : a)
            BV_CHECK(std::isfinite(x), "a tangent reached a blanked node");
        if (!oka || !okb)
          continue;
        for (int c = 0; c < 4; ++c)
          for (int bb = 0; bb < 4; ++bb)
            for (int ch = 0; ch < 3; ++ch)
              BV_CHECK(a[(3 + 4 * bb + 16 * c) * 3 + ch] == b[(0 + 4 * bb + 16 * c) * 3 + ch],
                "shared face point differs between cells %d and %d", ci, ci + 1);
      }
}

// The monotone limiter keeps data inside the range of the cell's corner values.
void TestMonotoneLimiter()
{
  const int dims[3] = { 6, 6, 6 };
  // A step (shock) in i: Catmull-Rom overshoots, the limited operator must not.
  NodeFn f = [](int i, int j, int k, int) { return (i >= 3 ? 1.0 : 0.0) + 0.01 * j * k; };
  const uint8_t limit[1] = { 1 };
  bool overshoots = false;
  for (int ck = 0; ck < 5; ++ck)
    for (int cj = 0; cj < 5; ++cj)
      for (int ci = 0; ci < 5; ++ci)
      {
        std::vector<double> plain, lim;
        Cell(dims, ci, cj, ck, 1, 1.0, f, plain);
        Cell(dims, ci, cj, ck, 1, 1.0, f, lim, limit);
        double lo = 1e300, hi = -1e300;
        for (int c = 0; c < 2; ++c)
          for (int b = 0; b < 2; ++b)
            for (int a = 0; a < 2; ++a)
            {
              lo = std::min(lo, f(ci + a, cj + b, ck + c, 0));
              hi = std::max(hi, f(ci + a, cj + b, ck + c, 0));
            }
        for (int n = 0; n < 64; ++n)
        {
          BV_CHECK(lim[n] >= lo - 1e-15 && lim[n] <= hi + 1e-15, "limited control value outside");
          overshoots = overshoots || plain[n] < lo - 1e-9 || plain[n] > hi + 1e-9;
        }
      }
  BV_CHECK(overshoots, "the unlimited operator was expected to overshoot at the step");
  // Affine data is untouched by the limiter (beta <= 2 keeps tangents within 3 chords).
  NodeFn g = [](int i, int j, int k, int) { return 2.0 * i - j + 0.5 * k; };
  std::vector<double> a, b;
  Cell(dims, 0, 2, 4, 1, 1.0, g, a);
  Cell(dims, 0, 2, 4, 1, 1.0, g, b, limit);
  for (int n = 0; n < 64; ++n)
    BV_CHECK_NEAR(a[n], b[n], 1e-14, "limiter changed affine data");
}

// The 1-D operator on a two-node grid (no neighbours at all) is the elevated chord.
void TestTwoNodes()
{
  const double v[4] = { 0.0, 2.0, 5.0, 0.0 };
  double out[4];
  bv::SegmentBezier(v, false, false, 1.0, false, out);
  BV_CHECK_NEAR(out[1], 3.0, 1e-15, "two-node inner point");
  BV_CHECK_NEAR(out[2], 4.0, 1e-15, "two-node inner point");
}
} // namespace

// The interior path (every node valid, four channels, unrolled) gives the general path's
// control points bit for bit (cells across the boundary share control points with it), with
// and without the limiter on the fourth channel; with a geometry channel limited too, the
// general path's (the interior path leaves such cells to it).
void TestInteriorPathIsGeneralPath()
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    double window4[64 * 4], window5[64 * 5];
    for (int n = 0; n < 64; ++n)
      for (int ch = 0; ch < 5; ++ch)
      {
        const double v = u(rng);
        if (ch < 4)
          window4[4 * n + ch] = v;
        window5[5 * n + ch] = ch < 4 ? window4[4 * n + ch] : v;
      }
    uint8_t valid[64];
    std::fill(valid, valid + 64, uint8_t(1));
    const double beta = trial % 3 == 0 ? 1.0 : 0.2 + 1.7 * (trial % 7) / 6.0;
    // Every fifth trial limits a geometry channel too, which the interior path does not do: it
    // must then leave the cell to the general path.
    const uint8_t geometry = trial % 5 == 4 ? 1 : 0;
    const uint8_t limit4[4] = { 0, geometry, 0, uint8_t(trial % 2) };
    const uint8_t limit5[5] = { 0, geometry, 0, uint8_t(trial % 2), 0 };
    double out4[64 * 4], out5[64 * 5];
    bv::CellControlPoints(window4, valid, 4, beta, limit4, out4); // the interior path
    bv::CellControlPoints(window5, valid, 5, beta, limit5, out5); // the general path
    int differ = 0;
    for (int n = 0; n < 64; ++n)
      for (int ch = 0; ch < 4; ++ch)
        differ += std::memcmp(&out4[4 * n + ch], &out5[5 * n + ch], sizeof(double)) != 0 ? 1 : 0;
    BV_CHECK(
      differ == 0, "trial %d: %d of 256 control values differ between the paths", trial, differ);
  }
}

int main()
{
  TestInteriorPathIsGeneralPath();
  TestAffineInPosition();
  TestQuadraticInterior();
  TestC1AcrossFaces();
  TestPaperFormulas();
  TestSharingAndBlanking();
  TestMonotoneLimiter();
  TestTwoNodes();
  return BV_TEST_RESULT();
}
