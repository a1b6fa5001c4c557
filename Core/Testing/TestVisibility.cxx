// SPDX-License-Identifier: BSD-3-Clause
// Visibility order on exact properties: MinZ is sorted by its key; the topological order of a
// warped (convex) structured grid is a permutation of the active cells that puts every cell
// after each face neighbour in front of it, with no cycle, for perspective and parallel views
// from many directions; blanked cells are left out.
#include "bvTestUtilities.h"
#include "bvVisibility.h"

#include <vector>

namespace
{
const int Dims[3] = { 7, 6, 5 };

glm::dvec3 Point(int i, int j, int k)
{
  const double s = i / 6.0, t = j / 5.0, r = k / 4.0;
  return glm::dvec3(
    s + 0.03 * std::sin(3 * t), t + 0.03 * std::sin(2 * r + s), 0.8 * r + 0.03 * std::cos(4 * s));
}

void Check(const bv::ViewPoint& view, bool blank)
{
  const int cells[3] = { Dims[0] - 1, Dims[1] - 1, Dims[2] - 1 };
  const int64_t n = int64_t(cells[0]) * cells[1] * cells[2];
  std::vector<uint8_t> front, behind, active(n, 1);
  bv::StructuredFaceOrder(Dims, Point, view, front, behind);
  if (blank)
    active[n / 2] = active[3] = 0;
  std::vector<float> key(n);
  for (int64_t c = 0; c < n; ++c)
  {
    const int i = c % cells[0], j = (c / cells[0]) % cells[1], k = c / (cells[0] * cells[1]);
    const glm::dvec3 centre = 0.5 * (Point(i, j, k) + Point(i + 1, j + 1, k + 1));
    key[c] =
      float(view.Parallel ? -glm::dot(centre, view.TowardViewer) : glm::length(centre - view.Eye));
  }
  std::vector<int64_t> order;
  auto nb = [&](int64_t c, int f) { return bv::StructuredNeighbour(cells, c, f); };
  const int64_t forced = bv::TopologicalOrder(n, key, front, behind, active, nb, order);
  BV_CHECK(forced == 0, "%lld cells forced out of cycles in a convex grid", (long long)forced);
  std::vector<int64_t> position(n, -1);
  for (size_t p = 0; p < order.size(); ++p)
  {
    BV_CHECK(position[order[p]] < 0, "cell %lld emitted twice", (long long)order[p]);
    position[order[p]] = int64_t(p);
  }
  const int64_t expected = blank ? n - 2 : n;
  BV_CHECK(int64_t(order.size()) == expected, "%zu cells ordered, %lld active", order.size(),
    (long long)expected);
  int violations = 0, decided = 0;
  for (int64_t c = 0; c < n; ++c)
    for (int f = 0; f < 6; ++f)
    {
      const int64_t m = nb(c, f);
      if (m < 0 || !active[m] || !active[c])
        continue;
      const bool mFront = front[c] & (1u << f), mBehind = behind[c] & (1u << f);
      BV_CHECK(!(mFront && mBehind), "face %lld/%d both in front and behind", (long long)c, f);
      // The neighbour's own view of the face agrees.
      const int back = f ^ 1;
      BV_CHECK(mFront == bool(behind[m] & (1u << back)) && mBehind == bool(front[m] & (1u << back)),
        "faces of %lld and %lld disagree", (long long)c, (long long)m);
      decided += mFront || mBehind;
      if (mFront && position[m] > position[c])
        ++violations;
    }
  BV_CHECK(
    decided > 0 && violations == 0, "%d of %d face constraints violated", violations, decided);
  if (!blank)
  {
    // The cell nearest the eye comes first in a convex grid (it has nothing in front of it).
    const std::vector<int64_t> byKey = bv::MinZOrder(key);
    for (size_t p = 1; p < byKey.size(); ++p)
      BV_CHECK(key[byKey[p - 1]] <= key[byKey[p]], "MinZ not sorted at %zu", p);
  }
}
} // namespace

// A visibility cycle 0 -> 1 -> 2 -> 0 (each cell's "next" neighbour is in front of it) and a
// lone cell 3: the cycle is detected (one cell forced, the nearest), then resolved in order.
void CheckCycle()
{
  const int64_t n = 4;
  std::vector<float> key = { 1.f, 2.f, 3.f, 4.f };
  std::vector<uint8_t> front(n, 0), behind(n, 0), active(n, 1);
  for (int c = 0; c < 3; ++c)
  {
    front[c] = 1u << 0;  // face 0: the next cell, in front
    behind[c] = 1u << 1; // face 1: the previous cell, behind
  }
  auto nb = [](int64_t c, int f) -> int64_t
  {
    if (c == 3)
      return -1;
    return f == 0 ? (c + 1) % 3 : (f == 1 ? (c + 2) % 3 : -1);
  };
  std::vector<int64_t> order;
  const int64_t forced = bv::TopologicalOrder(n, key, front, behind, active, nb, order);
  BV_CHECK(forced == 1, "%lld cells forced out of the cycle, expected 1", (long long)forced);
  const std::vector<int64_t> expect = { 3, 0, 2, 1 };
  BV_CHECK(order == expect, "cycle order of %zu cells is not 3, 0, 2, 1", order.size());
}

int main()
{
  CheckCycle();
  for (int d = 0; d < 40; ++d)
  {
    const double th = 0.7 * d, ph = 0.31 * d;
    const glm::dvec3 dir(
      std::cos(th) * std::sin(ph + 0.2), std::sin(th) * std::sin(ph + 0.2), std::cos(ph + 0.2));
    bv::ViewPoint persp;
    persp.Eye = glm::dvec3(0.5, 0.5, 0.4) + 3.0 * dir;
    Check(persp, d % 2 == 0);
    bv::ViewPoint par;
    par.Parallel = true;
    par.TowardViewer = dir;
    Check(par, d % 3 == 0);
  }
  return BV_TEST_RESULT();
}
