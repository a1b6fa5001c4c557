// SPDX-License-Identifier: BSD-3-Clause
// Visibility order on exact properties: MinZ is sorted by its key; the topological order of a
// warped (convex) structured grid is a permutation of the active cells that puts every cell
// after each face neighbour in front of it, with no cycle, for perspective and parallel views
// from many directions; blanked cells are left out. Visibility cycles: grouped as strongly
// connected components, ordered after everything in front of them (and after every cell not
// behind one), marked. The order is published in final prefixes while made. The masks decided
// plane by plane, by parity (the mapper's threads), are the serial ones. The ready cells'
// packed queue pops in the order of (key, cell) pairs. Keys in steps, and steps refined by
// tiles of the grid, keep their order, and the topological order from them keeps every face
// constraint.
#include "bvTestUtilities.h"
#include "bvVisibility.h"

#include <algorithm>
#include <array>
#include <limits>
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

void Check(const bv::ViewPoint& view, bool blank, int steps = 0, int tile = 0)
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
  if (steps > 0)
    bv::QuantizeKeys(key, active, steps); // the mapper's keys: any order of ties is valid
  if (steps > 0 && tile > 0)
  {
    bv::CellBlock block;
    block.Count = n;
    std::copy(cells, cells + 3, block.Cells);
    bv::TileKeys(key, active, steps, { block }, tile);
  }
  std::vector<int64_t> order;
  std::vector<uint8_t> cycle;
  auto nb = [&](int64_t c, int f) { return bv::StructuredNeighbour(cells, c, f); };
  // The order asks only across faces with a front or behind bit (the mapper's neighbours
  // there are a stride away).
  int unasked = 0;
  auto asked = [&](int64_t c, int f)
  {
    unasked += ((front[c] | behind[c]) & (1u << f)) ? 0 : 1;
    return nb(c, f);
  };
  const int64_t inCycles = bv::TopologicalOrder(n, key, front, behind, active, asked, order, cycle);
  BV_CHECK(unasked == 0, "the order asked across %d faces without a bit", unasked);
  BV_CHECK(inCycles == 0 && cycle == std::vector<uint8_t>(order.size(), bv::NotInCycle),
    "%lld cells in cycles in a convex grid", (long long)inCycles);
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

// Cells on faces given as a table: nb[c][f], with "m in front of c" as front bit f of c and
// behind bit f' of m.
struct Graph
{
  std::vector<std::array<int64_t, 6>> Nb;
  std::vector<uint8_t> Front, Behind;
  explicit Graph(int64_t n)
    : Nb(size_t(n))
    , Front(size_t(n), 0)
    , Behind(size_t(n), 0)
  {
    for (auto& f : this->Nb)
      f.fill(-1);
  }
  // m is in front of c, across a new face.
  void InFront(int64_t m, int64_t c)
  {
    int fc = 0, fm = 0;
    while (this->Nb[c][fc] >= 0)
      ++fc;
    while (this->Nb[m][fm] >= 0)
      ++fm;
    this->Nb[c][fc] = m;
    this->Nb[m][fm] = c;
    this->Front[c] |= uint8_t(1u << fc);
    this->Behind[m] |= uint8_t(1u << fm);
  }
};

// A visibility cycle 0 -> 1 -> 2 -> 0 (each cell's next in front of it), cell 4 in front of
// cell 0, cell 5 behind cell 2, a lone cell 3 and a second cycle 6 <-> 7 behind 5: the cycles
// are counted (5 cells), grouped and marked, and the order respects every face outside them.
void CheckCycle()
{
  const int64_t n = 8;
  Graph g(n);
  g.InFront(1, 0);
  g.InFront(2, 1);
  g.InFront(0, 2);
  g.InFront(4, 0);
  g.InFront(2, 5);
  g.InFront(5, 6);
  g.InFront(6, 7);
  g.InFront(7, 6);
  const std::vector<float> key = { 1.f, 2.f, 3.f, 4.f, 5.f, 0.5f, 6.f, 0.1f };
  std::vector<uint8_t> active(n, 1);
  // Asked only across faces with a front or behind bit, in the cycles' pass too.
  int unasked = 0;
  auto nb = [&](int64_t c, int f)
  {
    unasked += ((g.Front[size_t(c)] | g.Behind[size_t(c)]) & (1u << f)) ? 0 : 1;
    return g.Nb[size_t(c)][size_t(f)];
  };
  std::vector<int64_t> order;
  std::vector<uint8_t> cycle;
  int64_t inCycles = bv::TopologicalOrder(n, key, g.Front, g.Behind, active, nb, order, cycle);
  BV_CHECK(inCycles == 5, "%lld cells in cycles, expected 5", (long long)inCycles);
  BV_CHECK(unasked == 0, "the order asked across %d faces without a bit", unasked);
  // Ready components by their smallest key: {3} (key 4) and {4} (5) first, then the chain
  // {4} -> {0,1,2} -> {5} -> {6,7}; a cycle's cells by key.
  const std::vector<int64_t> expect = { 3, 4, 0, 1, 2, 5, 7, 6 };
  const std::vector<uint8_t> marks = { 0, 0, 1, 1, 2, 0, 1, 2 };
  BV_CHECK(order == expect, "cycle order of %zu cells is not 3 4 0 1 2 5 7 6", order.size());
  BV_CHECK(cycle == marks, "cycle marks of %zu cells are wrong", cycle.size());

  // Leaving out cell 1 breaks the first cycle: only 6 <-> 7 remains.
  active[1] = 0;
  inCycles = bv::TopologicalOrder(n, key, g.Front, g.Behind, active, nb, order, cycle);
  BV_CHECK(inCycles == 2 && order.size() == 7, "%lld cells in cycles of %zu, expected 2 of 7",
    (long long)inCycles, order.size());
  std::vector<int64_t> component;
  const int64_t nc = bv::FrontToBackComponents(n, g.Behind, active, nb, component);
  BV_CHECK(
    nc == 6 && component[1] == -1 && component[6] == component[7] && component[0] != component[2],
    "%lld components, expected 6 with 6 and 7 together", (long long)nc);

  // The cells not behind a cycle come first, whatever their keys: the lone cell 3, keyed after
  // everything else now, still comes before the cycle it is not behind (ordered by components
  // from the start, it would come last). Published once, complete.
  active[1] = 1;
  std::vector<float> late = key;
  late[3] = 9.f;
  std::vector<int64_t> published;
  inCycles = bv::TopologicalOrder(n, late, g.Front, g.Behind, active, nb, order, cycle,
    [&](int64_t k) { published.push_back(k); });
  const std::vector<int64_t> lateExpect = { 4, 3, 0, 1, 2, 5, 7, 6 };
  BV_CHECK(inCycles == 5 && order == lateExpect && cycle == marks,
    "cycle order with a late lone cell is not 4 3 0 1 2 5 7 6");
  BV_CHECK(published == std::vector<int64_t>{ 8 }, "the cycle's order published %zu times",
    published.size());
}

// The order is published while it is made: at least every 1024 cells, each time a prefix of
// the final order (the entries then read are never rewritten), the last time all of it.
void CheckPublish()
{
  const int dims[3] = { 25, 21, 11 };
  const int cells[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const int64_t n = int64_t(cells[0]) * cells[1] * cells[2];
  auto point = [](int i, int j, int k)
  { return glm::dvec3(i + 0.2 * std::sin(0.3 * j), j + 0.2 * std::cos(0.4 * k), 0.9 * k); };
  bv::ViewPoint view;
  view.Eye = glm::dvec3(40.0, -30.0, 50.0);
  std::vector<uint8_t> front, behind, active(n, 1);
  bv::StructuredFaceOrder(dims, point, view, front, behind);
  active[7] = 0;
  std::vector<float> key(n);
  for (int64_t c = 0; c < n; ++c)
  {
    const int i = c % cells[0], j = (c / cells[0]) % cells[1], k = c / (cells[0] * cells[1]);
    key[c] = float(glm::length(point(i, j, k) - view.Eye));
  }
  auto nb = [&](int64_t c, int f) { return bv::StructuredNeighbour(cells, c, f); };
  std::vector<int64_t> order;
  std::vector<uint8_t> cycle;
  std::vector<std::vector<int64_t>> prefixes;
  int wrongSize = 0;
  const int64_t inCycles = bv::TopologicalOrder(n, key, front, behind, active, nb, order, cycle,
    [&](int64_t k)
    {
      wrongSize += order.size() == size_t(n - 1) && cycle.size() == size_t(n - 1) ? 0 : 1;
      prefixes.emplace_back(order.begin(), order.begin() + k);
    });
  BV_CHECK(inCycles == 0 && order.size() == size_t(n - 1), "%lld in cycles, %zu ordered",
    (long long)inCycles, order.size());
  BV_CHECK(wrongSize == 0, "order or cycle not sized before %d publications", wrongSize);
  BV_CHECK(!prefixes.empty() && prefixes.back().size() == order.size(),
    "the last publication is not the whole order");
  size_t last = 0;
  for (const auto& p : prefixes)
  {
    BV_CHECK(
      p.size() >= last && p.size() - last <= 1024, "published %zu after %zu", p.size(), last);
    BV_CHECK(
      std::equal(p.begin(), p.end(), order.begin()), "a published prefix of %zu changed", p.size());
    last = p.size();
  }
  // The same order as without publishing.
  std::vector<int64_t> plain;
  std::vector<uint8_t> plainCycle;
  bv::TopologicalOrder(n, key, front, behind, active, nb, plain, plainCycle);
  BV_CHECK(plain == order && plainCycle == cycle, "publishing changed the order");
}

/// The planes of each axis split by parity (StructuredFacePlanes and StructuredFacePlaneAt, as
/// the mapper's threads take them) are each plane once, and decided plane by plane in that
/// order give the serial masks, for grids of 2 to 7 points (1 to 6 cells, 0 to 5 inner planes)
/// along each axis.
void CheckPlanes(const bv::ViewPoint& view)
{
  for (int n = 2; n <= 7; ++n)
  {
    const int dims[3] = { n, 9 - n, 3 + n % 3 };
    const int64_t cells = int64_t(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1);
    std::vector<uint8_t> front, behind;
    bv::StructuredFaceOrder(dims, Point, view, front, behind);
    std::vector<uint8_t> f2(cells, 0), b2(cells, 0);
    for (int axis = 0; axis < 3; ++axis)
    {
      std::vector<int> seen(dims[axis], 0);
      for (int parity = 1; parity >= 0; --parity) // the odd planes first: the order is free
        for (int i = 0; i < bv::StructuredFacePlanes(dims, axis, parity); ++i)
        {
          const int plane = bv::StructuredFacePlaneAt(parity, i);
          BV_CHECK(
            plane >= 1 && plane < dims[axis] - 1, "plane %d of %d cells", plane, dims[axis] - 1);
          if (plane < 1 || plane >= dims[axis] - 1)
            continue;
          ++seen[plane];
          bv::StructuredFacePlane(dims, Point, view, f2.data(), b2.data(), axis, plane);
        }
      for (int plane = 1; plane < dims[axis] - 1; ++plane)
        BV_CHECK(seen[plane] == 1, "plane %d of axis %d taken %d times", plane, axis, seen[plane]);
    }
    BV_CHECK(f2 == front && b2 == behind, "plane-by-plane masks differ (%d points)", n);
  }
}

/// StructuredNeighbour against the cell's (i, j, k): every face of every cell of grids of 1 to
/// 4 cells per axis.
void CheckNeighbours()
{
  for (int ni = 1; ni <= 4; ++ni)
    for (int nj = 1; nj <= 4; ++nj)
      for (int nk = 1; nk <= 4; ++nk)
      {
        const int cells[3] = { ni, nj, nk };
        for (int k = 0; k < nk; ++k)
          for (int j = 0; j < nj; ++j)
            for (int i = 0; i < ni; ++i)
            {
              const int ijk[3] = { i, j, k };
              const int64_t c = i + int64_t(ni) * (j + int64_t(nj) * k);
              for (int f = 0; f < 6; ++f)
              {
                int n[3] = { i, j, k };
                n[f / 2] += f % 2 ? 1 : -1;
                const bool inside = n[f / 2] >= 0 && n[f / 2] < cells[f / 2];
                const int64_t expected =
                  inside ? n[0] + int64_t(ni) * (n[1] + int64_t(nj) * n[2]) : -1;
                const int64_t got = bv::StructuredNeighbour(cells, c, f);
                BV_CHECK(got == expected,
                  "neighbour of cell (%d %d %d) of %d x %d x %d through face %d: %lld, not %lld",
                  ijk[0], ijk[1], ijk[2], ni, nj, nk, f, (long long)got, (long long)expected);
              }
            }
      }
}

/// The ready cells' packed 64-bit entries pop in the order of (key, cell) pairs: keys with
/// ties, both zeros, infinities and negatives, pushed and popped interleaved.
void CheckReadyCells()
{
  const float inf = std::numeric_limits<float>::infinity();
  const float keys[] = { 0.f, -0.f, 1.f, -1.f, 1e-30f, -1e-30f, 3.5f, inf, -inf, 1.f, 0.f, -0.f,
    2.25f, -2.25f, 1e30f, -1e30f, 3.5f, 7e-45f, -7e-45f };
  const int nk = static_cast<int>(sizeof(keys) / sizeof(keys[0]));
  for (int i = 0; i < nk; ++i)
    for (int j = 0; j < nk; ++j)
    {
      const bool less = keys[i] < keys[j],
                 packedLess = bv::detail::ReadyCells<true>::OrderBits(keys[i]) <
        bv::detail::ReadyCells<true>::OrderBits(keys[j]);
      BV_CHECK(less == packedLess, "key order %g < %g: packed %d, float %d", keys[i], keys[j],
        packedLess, less);
    }
  bv::detail::ReadyCells<true> packed;
  bv::detail::ReadyCells<false> pairs;
  uint32_t state = 12345;
  int popped = 0;
  for (int round = 0; round < 2000; ++round)
  {
    state = state * 1664525u + 1013904223u;
    if ((state >> 28) < 10 || packed.Empty())
    {
      const float key = keys[(state >> 8) % nk];
      const int64_t c = (state >> 4) % 50; // repeated cells too: ties on both fields
      packed.Push(key, c);
      pairs.Push(key, c);
    }
    else
    {
      const int64_t a = packed.Pop(), b = pairs.Pop();
      ++popped;
      BV_CHECK(a == b, "pop %d: packed %lld, pairs %lld", popped, (long long)a, (long long)b);
      BV_CHECK(packed.Empty() == pairs.Empty(), "pop %d: one queue empty", popped);
    }
  }
  BV_CHECK(popped > 100, "only %d pops", popped);
}

void CheckQuantizeKeys()
{
  const float inf = std::numeric_limits<float>::infinity();
  uint32_t state = 777;
  std::vector<float> key(500);
  std::vector<uint8_t> active(key.size(), 1);
  for (size_t c = 0; c < key.size(); ++c)
  {
    state = state * 1664525u + 1013904223u;
    key[c] = -3.f + 10.f * float(state >> 8) / float(1u << 24);
    if (c % 37 == 5)
      key[c] = c % 2 ? inf : -inf;
    if (c % 41 == 7)
      active[c] = 0;
  }
  key[11] = key[12]; // a tie
  const std::vector<float> exact = key;
  const int steps = 64;
  bv::QuantizeKeys(key, active, steps);
  bool first = false, last = false;
  for (size_t c = 0; c < key.size(); ++c)
  {
    if (!active[c] || !std::isfinite(exact[c]))
    {
      BV_CHECK(key[c] == exact[c] || (std::isnan(key[c]) && std::isnan(exact[c])),
        "key %zu changed: inactive or infinite", c);
      continue;
    }
    BV_CHECK(key[c] == std::floor(key[c]) && key[c] >= 0.f && key[c] <= steps - 1,
      "key %zu: step %g of %d", c, key[c], steps);
    first |= key[c] == 0.f;
    last |= key[c] == steps - 1;
    for (size_t d = 0; d < key.size(); ++d)
      if (active[d] && std::isfinite(exact[d]) && exact[c] < exact[d])
        BV_CHECK(key[c] <= key[d], "keys %zu < %zu: steps %g > %g", c, d, key[c], key[d]);
  }
  BV_CHECK(first && last, "the smallest key not in step 0 or the largest not in the last");
  BV_CHECK(key[11] == key[12], "tied keys in different steps");
  std::vector<float> equal(10, 2.5f);
  bv::QuantizeKeys(equal, std::vector<uint8_t>(10, 1), steps);
  BV_CHECK(equal == std::vector<float>(10, 0.f), "equal keys not all in step 0");
  std::vector<float> none = { inf, -inf, 1.f };
  const std::vector<float> noneBefore = none;
  bv::QuantizeKeys(none, std::vector<uint8_t>{ 1, 1, 0 }, steps);
  BV_CHECK(none == noneBefore, "keys changed without a finite active one");
}

// Steps refined by tiles: every key is its step times the tiles plus its tile (structured
// bricks, runs of an unstructured block, numbered block after block), exact, in the steps'
// order; keys outside the blocks, inactive or infinite unchanged; the edge grows to keep the
// keys below 2^24.
void CheckTileKeys()
{
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<bv::CellBlock> blocks(3);
  blocks[0].First = 0;
  blocks[0].Count = 60;
  blocks[0].Cells[0] = 5, blocks[0].Cells[1] = 4, blocks[0].Cells[2] = 3;
  blocks[1].First = 60;
  blocks[1].Count = 30; // unstructured
  blocks[2].First = 90;
  blocks[2].Count = 54;
  blocks[2].Cells[0] = 3, blocks[2].Cells[1] = 9, blocks[2].Cells[2] = 2;
  const int edge = 2, steps = 7;
  const int64_t tiles = bv::TileCount(blocks, edge);
  BV_CHECK(tiles == 3 * 2 * 2 + 4 + 2 * 5 * 1, "%lld tiles", (long long)tiles);
  // The expected tile of every cell, counted independently.
  std::vector<int64_t> tileOf(150, -1);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i)
        tileOf[i + 5 * (j + 4 * k)] = i / 2 + 3 * (j / 2 + 2 * (k / 2));
  for (int c = 0; c < 30; ++c)
    tileOf[60 + c] = 12 + c / 8;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 3; ++i)
        tileOf[90 + i + 3 * (j + 9 * k)] = 16 + i / 2 + 2 * (j / 2);
  std::vector<float> key(150);
  std::vector<uint8_t> active(key.size(), 1);
  uint32_t state = 4242;
  for (size_t c = 0; c < key.size(); ++c)
  {
    state = state * 1664525u + 1013904223u;
    key[c] = float((state >> 8) % steps);
    if (c % 23 == 4)
      key[c] = c % 2 ? inf : -inf;
    if (c % 29 == 9)
      active[c] = 0;
  }
  const std::vector<float> before = key;
  BV_CHECK(bv::TileKeys(key, active, steps, blocks, edge) == edge, "the edge changed");
  for (size_t c = 0; c < key.size(); ++c)
  {
    if (tileOf[c] < 0 || !active[c] || !std::isfinite(before[c]))
    {
      BV_CHECK(key[c] == before[c], "key %zu changed: outside, inactive or infinite", c);
      continue;
    }
    const double expected = double(before[c]) * double(tiles) + double(tileOf[c]);
    BV_CHECK(key[c] == expected, "key %zu: %g, expected step %g tile %lld", c, key[c], before[c],
      (long long)tileOf[c]);
    for (size_t d = 0; d < key.size(); ++d)
      if (tileOf[d] >= 0 && active[d] && std::isfinite(before[d]) && before[c] < before[d])
        BV_CHECK(key[c] < key[d], "keys %zu < %zu out of order", c, d);
  }
  // A grid too large for exact keys in bricks of 8: the edge doubles (16 steps x 2^21 bricks
  // of 8^3 is 2^25; x 2^18 of 16^3, 2^22).
  std::vector<bv::CellBlock> large(1);
  large[0].Count = int64_t(1) << 30;
  large[0].Cells[0] = large[0].Cells[1] = large[0].Cells[2] = 1024;
  const int grown = bv::TileEdge(16, large, 8);
  BV_CHECK(grown == 16 && 16 * bv::TileCount(large, grown) < (int64_t(1) << 24),
    "edge %d for 1024^3 cells in 16 steps", grown);
  BV_CHECK(bv::TileEdge(16, blocks, 8) == 8, "a small grid's edge grew");
  // Steps beyond [0, steps) clamp to it; no blocks: nothing changes.
  std::vector<float> wild = { -3.f, 2.5f, 40.f };
  bv::CellBlock run;
  run.Count = 3;
  bv::TileKeys(wild, std::vector<uint8_t>(3, 1), 4, { run }, 2);
  BV_CHECK(wild == std::vector<float>({ 0.f, 2.f, 3.f }), "steps not clamped: %g %g %g", wild[0],
    wild[1], wild[2]);
  std::vector<float> untouched = { 1.f, 2.f };
  bv::TileKeys(untouched, std::vector<uint8_t>(2, 1), 4, {}, 2);
  BV_CHECK(untouched == std::vector<float>({ 1.f, 2.f }), "keys changed without blocks");
}

int main()
{
  CheckCycle();
  CheckPublish();
  CheckReadyCells();
  CheckQuantizeKeys();
  CheckTileKeys();
  CheckNeighbours();
  {
    bv::ViewPoint persp;
    persp.Eye = glm::dvec3(2.1, -1.3, 1.7);
    CheckPlanes(persp);
  }
  for (int d = 0; d < 40; ++d)
  {
    const double th = 0.7 * d, ph = 0.31 * d;
    const glm::dvec3 dir(
      std::cos(th) * std::sin(ph + 0.2), std::sin(th) * std::sin(ph + 0.2), std::cos(ph + 0.2));
    bv::ViewPoint persp;
    persp.Eye = glm::dvec3(0.5, 0.5, 0.4) + 3.0 * dir;
    Check(persp, d % 2 == 0);
    Check(persp, d % 2 == 0, 1 + d % 5);            // 1 to 5 steps: many ties
    Check(persp, d % 2 == 1, 1 + d % 3, 1 + d % 4); // and tiles of 1 to 4 cells
    bv::ViewPoint par;
    par.Parallel = true;
    par.TowardViewer = dir;
    Check(par, d % 3 == 0);
    Check(par, d % 3 == 0, 1 + d % 5);
    Check(par, d % 3 == 1, 1 + d % 3, 1 + d % 4);
  }
  return BV_TEST_RESULT();
}
