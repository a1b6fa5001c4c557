// SPDX-License-Identifier: BSD-3-Clause
// Opacity corrections (eqs. 6-8, section 2.4, VTK's unit distance) and compositing.
#include "bvOpacity.h"
#include "bvTestUtilities.h"

#include <limits>

int main()
{
  // eq. 8: n layers of alpha_layer composite back to alpha (eq. 6 iterated).
  for (double alpha : { 0.0, 0.01, 0.3, 0.75, 0.99, 0.999 })
    for (int n : { 1, 2, 7, 64, 500 })
    {
      const double layer = bv::LayerOpacity(alpha, n);
      BV_CHECK_NEAR(bv::CompositeLayers(layer, n), alpha, 1e-6, "eq. 8 round trip");
      // eq. 5 with eq. 7: compositing alpha n times gives 1 - exp(-phi(alpha) n).
      BV_CHECK_NEAR(
        bv::CompositeLayers(alpha, n), 1 - std::exp(-bv::Phi(alpha) * n), 1e-9, "eq. 5");
    }
  // The table matches the formula within its quantisation, for thickness 1 and N.
  bv::LayerOpacityTable table;
  table.Build(1025, 64, 1.0);
  for (double alpha : { 0.0, 0.25, 0.5, 1.0 })
    for (int n : { 1, 3, 64 })
      BV_CHECK_NEAR(table.Lookup(alpha, n), bv::LayerOpacity(alpha, n), 1e-6, "table");
  const double N = bv::NonLinearThickness(1.0, 32);
  BV_CHECK_NEAR(N, std::log(32.0), 1e-15, "N = gamma ln m");
  BV_CHECK_NEAR(bv::NonLinearThickness(2.5, 40), 2.5 * std::log(40.0), 1e-14, "gamma");
  BV_CHECK(bv::NonLinearThickness(1.0, 1) > 0.0, "thickness floor for m = 1");
  bv::LayerOpacityTable nl;
  nl.Build(1025, 16, N);
  // A voxel of n layers through the non-linear transfer: n layers give alpha' with N layers of
  // alpha' compositing to alpha.
  const double a = 0.5;
  const double voxel = bv::CompositeLayers(nl.Lookup(a, 8), 8);
  BV_CHECK_NEAR(bv::CompositeLayers(bv::LayerOpacity(a, N), 1), voxel, 1e-5, "non-linear voxel");
  // Physical: k slabs of thickness L/k composite to 1 - (1 - alpha)^(L/u), for any split.
  const double u = 0.7, L = 2.3, alpha = 0.4;
  for (int k : { 1, 5, 333 })
  {
    double o = 0.0;
    for (int i = 0; i < k; ++i)
      o = (1 - o) * bv::PhysicalOpacity(alpha, L / k, u) + o;
    BV_CHECK_NEAR(o, 1 - std::pow(1 - alpha, L / u), 1e-12, "physical telescopes");
  }
  BV_CHECK_NEAR(bv::PhysicalOpacity(alpha, u, u), alpha, 1e-15, "unit distance gives alpha");
  BV_CHECK(bv::PhysicalOpacity(alpha, 0.0, u) == 0.0, "zero thickness is transparent");
  // Front-to-back compositing of premultiplied RGBA: equals back-to-front "over".
  float c[3][4] = { { 1, 0, 0, 0.3f }, { 0, 1, 0, 0.5f }, { 0, 0, 1, 0.8f } };
  bv::Pixel p;
  for (auto& s : c)
    bv::CompositeUnder(p, s[0], s[1], s[2], s[3]);
  float R = 0, G = 0, B = 0, A = 0;
  for (int i = 2; i >= 0; --i)
  {
    R = c[i][3] * c[i][0] + (1 - c[i][3]) * R;
    G = c[i][3] * c[i][1] + (1 - c[i][3]) * G;
    B = c[i][3] * c[i][2] + (1 - c[i][3]) * B;
    A = c[i][3] + (1 - c[i][3]) * A;
  }
  BV_CHECK_NEAR(p.R, R, 1e-6, "R");
  BV_CHECK_NEAR(p.G, G, 1e-6, "G");
  BV_CHECK_NEAR(p.B, B, 1e-6, "B");
  BV_CHECK_NEAR(p.A, A, 1e-6, "A");
  // The inline 1 - e^x against libm's -expm1(x), relative, from -1e-300 to -700 (both sides
  // of the Taylor branch, of every reduction step k, and below -40 where it is 1).
  double worstExp = 0.0;
  for (double x = -1e-300; x > -700.0; x *= 1.0137)
  {
    const double want = -std::expm1(x), got = bv::OneMinusExp(x);
    worstExp = std::max(worstExp, std::fabs(got - want) / want);
  }
  for (int i = 0; i <= 100000; ++i)
  {
    const double x = -45.0 * i / 100000.0 - 1e-12;
    worstExp = std::max(worstExp, std::fabs(bv::OneMinusExp(x) + std::expm1(x)) / -std::expm1(x));
  }
  BV_CHECK(worstExp < 1e-9, "1 - e^x off by %g relative", worstExp);
  BV_CHECK(bv::OneMinusExp(0.0) == 0.0 && std::isnan(bv::OneMinusExp(std::nan(""))) &&
      bv::OneMinusExp(-std::numeric_limits<double>::infinity()) == 1.0,
    "1 - e^x at 0, NaN, -inf");
  // Early termination: saturated after enough opaque samples.
  bv::Pixel q;
  int steps = 0;
  while (!q.Saturated() && steps < 100)
  {
    bv::CompositeUnder(q, 1, 1, 1, 0.5f);
    ++steps;
  }
  BV_CHECK(steps == 7, "0.5-opaque samples saturate (>= 0.99) after 7, got %d", steps);
  return BV_TEST_RESULT();
}
