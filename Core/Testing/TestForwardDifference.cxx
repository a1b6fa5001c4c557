// SPDX-License-Identifier: BSD-3-Clause
// 3-D forward differencing (eqs. 3-4) reproduces direct Bernstein evaluation at every lattice
// point within 1e-9 relative in double, for step counts up to 256 per axis.
#include "bvBernstein.h"
#include "bvForwardDifference.h"
#include "bvTestUtilities.h"

#include <algorithm>
#include <vector>

namespace
{
void Check(int nu, int nv, int nw, int nc)
{
  std::vector<double> ctrl(64 * nc);
  double scale = 0.0;
  for (auto& x : ctrl)
  {
    x = bvtest::Uniform(-100, 100);
    scale = std::max(scale, std::fabs(x));
  }
  bv::ForwardDifferencer fd;
  fd.Setup(ctrl.data(), nc, nu, nv, nw);
  // Per-axis Bernstein weights, so the direct evaluation of all points stays affordable.
  auto basis = [](int n)
  {
    std::vector<double> b(4 * (n + 1));
    double d[4];
    for (int i = 0; i <= n; ++i)
      bv::CubicBasis(static_cast<double>(i) / n, &b[4 * i], d);
    return b;
  };
  const auto bu = basis(nu), bv_ = basis(nv), bw = basis(nw);
  std::vector<double> sheet((nu + 1) * (nv + 1) * nc);
  std::vector<double> g(16 * nc); // control tensor contracted along w for this sheet
  double worst = 0.0;
  for (int r = 0; r <= nw; ++r)
  {
    fd.NextSheet(sheet.data());
    std::fill(g.begin(), g.end(), 0.0);
    for (int c = 0; c < 4; ++c)
      for (int ab = 0; ab < 16; ++ab)
        for (int ch = 0; ch < nc; ++ch)
          g[ab * nc + ch] += bw[4 * r + c] * ctrl[(ab + 16 * c) * nc + ch];
    for (int q = 0; q <= nv; ++q)
    {
      double h[4 * 8];
      for (int a = 0; a < 4; ++a)
        for (int ch = 0; ch < nc; ++ch)
        {
          double s = 0.0;
          for (int b = 0; b < 4; ++b)
            s += bv_[4 * q + b] * g[(a + 4 * b) * nc + ch];
          h[a * nc + ch] = s;
        }
      for (int p = 0; p <= nu; ++p)
        for (int ch = 0; ch < nc; ++ch)
        {
          double e = 0.0;
          for (int a = 0; a < 4; ++a)
            e += bu[4 * p + a] * h[a * nc + ch];
          worst = std::max(worst, std::fabs(e - sheet[(q * (nu + 1) + p) * nc + ch]));
        }
    }
  }
  BV_CHECK(worst <= 1e-9 * scale, "steps (%d,%d,%d): max error %.3g relative to %.3g", nu, nv, nw,
    worst / scale, 1e-9);
}
} // namespace

int main()
{
  Check(1, 1, 1, 4);
  Check(3, 5, 7, 4);
  Check(256, 2, 3, 5);
  Check(2, 256, 3, 5);
  Check(3, 2, 256, 5);
  Check(256, 256, 256, 1);
  // A permuted, flipped solid evaluates as the source at the mapped parameters.
  std::vector<double> src(64 * 2), dst(64 * 2);
  for (auto& x : src)
    x = bvtest::Uniform(-1, 1);
  const int axes[3] = { 2, 0, 1 };
  const bool flip[3] = { true, false, true };
  bv::PermuteSolid(src.data(), 2, axes, flip, dst.data());
  double a[2], b[2];
  const double u = 0.2, v = 0.7, w = 0.4; // new params -> source (v, 1-w, 1-u)
  bv::EvaluateSolid(dst.data(), 2, u, v, w, a);
  bv::EvaluateSolid(src.data(), 2, v, 1 - w, 1 - u, b);
  BV_CHECK_NEAR(a[0], b[0], 1e-14, "permute");
  BV_CHECK_NEAR(a[1], b[1], 1e-14, "permute");
  return BV_TEST_RESULT();
}
