// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvVisibility.h
 * @brief Visibility order of cells, front to back (VTK-free).
 *
 * - MinZ (Bethel 1993): cells sorted by their smallest view depth. Wrong where a long cell's
 *   near end is in front of a short cell that hides it (the paper's Figure 5).
 * - Topological (after Williams' MPVO): each face shared by two cells says, for the current
 *   eye point, which of the two is in front; a topological sort of that relation is a
 *   visibility order of a convex mesh. Ready cells are taken nearest first (a min-heap on the
 *   depth key), which also orders disconnected parts and non-convex meshes sensibly. Cells
 *   caught in visibility cycles are detected, counted and grouped: once only cells behind a
 *   cycle are left, the strongly connected components of the relation are ordered instead,
 *   and a renderer composites the ray segments of a cycle's cells sorted by depth per pixel,
 *   which is exact. The order can be read while it is made (TopologicalOrder's publish).
 */
#ifndef bvVisibility_h
#define bvVisibility_h

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <queue>
#include <type_traits>
#include <utility>
#include <vector>

namespace bv
{

/// Where the viewer is, in the cells' coordinates.
struct ViewPoint
{
  bool Parallel = false;
  glm::dvec3 Eye{ 0.0 };                    ///< perspective: the eye position
  glm::dvec3 TowardViewer{ 0.0, 0.0, 1.0 }; ///< parallel: unit direction to the viewer

  /// > 0 when the viewer is on the side of the plane (p, n) that n points to.
  double Side(const glm::dvec3& p, const glm::dvec3& n) const
  {
    return this->Parallel ? glm::dot(n, this->TowardViewer) : glm::dot(n, this->Eye - p);
  }

  /// The side of the quadrilateral face (p00, p10, p11, p01) whose corner-plane normal,
  /// (p11 - p00) x (p01 - p10), is oriented along `along`: > 0 viewer on the `along` side.
  double FaceSide(const glm::dvec3& p00, const glm::dvec3& p10, const glm::dvec3& p11,
    const glm::dvec3& p01, const glm::dvec3& along) const
  {
    glm::dvec3 n = glm::cross(p11 - p00, p01 - p10);
    if (glm::dot(n, along) < 0.0)
      n = -n;
    return this->Side(0.25 * (p00 + p10 + p11 + p01), n);
  }
};

/**
 * The depth keys of the active cells (key[c] where active[c]) in steps: finite keys become the
 * index of their step, floor(steps (k - lo) / (hi - lo)) clamped to steps - 1, lo and hi the
 * smallest and largest of them (all 0 where they are equal); infinite keys stay as they are.
 * The steps keep the keys' order (a key before another never comes after it), and cells
 * within one step tie, so that TopologicalOrder, which breaks ties by cell number, takes them in
 * the order of the grid: cells next to each other go one after the other. For a renderer
 * that reads the cells' nodes, their shared faces and their pixels in runs instead of all over
 * its memory (a 128^3 grid's frame took 12% less in 256 steps). Which of two ready cells
 * goes first is a heuristic in any case (no face relates them): their order only matters where
 * a ray leaves the volume and enters it again. Cells more than a step apart in depth keep the
 * exact keys' order; but the steps span the whole range, so a part far from the rest in depth
 * leaves the rest few of them.
 */
inline void QuantizeKeys(std::vector<float>& key, const std::vector<uint8_t>& active, int steps)
{
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const size_t n = std::min(key.size(), active.size());
  for (size_t c = 0; c < n; ++c)
    if (active[c] && std::isfinite(key[c]))
    {
      lo = std::min(lo, static_cast<double>(key[c]));
      hi = std::max(hi, static_cast<double>(key[c]));
    }
  if (!(lo <= hi))
    return; // no finite key
  const double scale = hi > lo ? std::max(steps, 1) / (hi - lo) : 0.0;
  const double last = std::max(steps, 1) - 1;
  for (size_t c = 0; c < n; ++c)
    if (active[c] && std::isfinite(key[c]))
      key[c] = static_cast<float>(std::min(last, std::floor((key[c] - lo) * scale)));
}

/// A block of cells for TileKeys: cells [First, First + Count) of the numbering. Cells[0] > 0:
/// a structured block of Cells[0] x Cells[1] x Cells[2] cells, i fastest (Count their
/// product); otherwise cells of no grid (unstructured), in whatever order they are numbered.
struct CellBlock
{
  int64_t First = 0;
  int64_t Count = 0;
  int Cells[3] = { 0, 0, 0 };
};

/// The tiles of edge (at least 1) cells per edge of TileKeys in block b: edge^3 bricks of a
/// structured block (partial ones at its ends), runs of edge^3 cells of an unstructured one.
inline int64_t BlockTiles(const CellBlock& b, int64_t edge)
{
  const int64_t e = std::max<int64_t>(edge, 1);
  if (b.Cells[0] <= 0)
    return (std::max<int64_t>(b.Count, 0) + e * e * e - 1) / (e * e * e);
  int64_t t = 1;
  for (int a = 0; a < 3; ++a)
    t *= (std::max(b.Cells[a], 0) + e - 1) / e;
  return t;
}

/// The tiles of all blocks (BlockTiles).
inline int64_t TileCount(const std::vector<CellBlock>& blocks, int edge)
{
  int64_t tiles = 0;
  for (const CellBlock& b : blocks)
    tiles += BlockTiles(b, edge);
  return tiles;
}

/// The edge TileKeys uses: edge (at least 1), doubled until steps x the tiles is below 2^24,
/// the integers a float holds exactly (up to 2^20: beyond, with millions of blocks, rounding
/// may tie keys of neighbouring steps, never reverse them).
inline int TileEdge(int steps, const std::vector<CellBlock>& blocks, int edge)
{
  edge = std::max(edge, 1);
  const int64_t limit = int64_t(1) << 24;
  while (edge < (1 << 20) && std::max(steps, 1) * TileCount(blocks, edge) >= limit)
    edge *= 2;
  return edge;
}

/**
 * The step keys of QuantizeKeys refined by tiles of the grid: the finite key of an active cell
 * of a block, its step s (an integer in [0, steps), clamped to it), becomes s x tiles + its
 * tile, tiles the number of tiles of all blocks (TileCount) and a cell's tile numbered from the
 * first of its block's: within a step, ready cells go tile by tile, and within a tile by cell
 * number (TopologicalOrder's tie-break). A renderer then visits bricks of edge^3 neighbouring
 * cells one after the other, the faces it keeps for a cell's neighbours read again while still
 * in its caches, instead of a whole plane of cells later (a 128^3 grid's frame took about 10%
 * less with 32 steps in bricks of 16^3 than with 256 steps alone). Steps still keep the keys'
 * order (cells a step apart stay in it). The edge is doubled while steps x tiles would reach
 * 2^24 (TileEdge), so the keys stay exact; it is returned. Keys outside every block, inactive
 * or infinite, stay as they are.
 */
inline int TileKeys(std::vector<float>& key, const std::vector<uint8_t>& active, int steps,
  const std::vector<CellBlock>& blocks, int edge = 8)
{
  steps = std::max(steps, 1);
  edge = TileEdge(steps, blocks, edge);
  const int64_t e = edge, e3 = e * e * e;
  const double tiles = static_cast<double>(TileCount(blocks, edge));
  const double last = steps - 1;
  const int64_t size = static_cast<int64_t>(std::min(key.size(), active.size()));
  auto set = [&](int64_t c, double tile)
  {
    if (c < 0 || c >= size || !active[c] || !std::isfinite(key[c]))
      return;
    const double s = std::min(last, std::max(0.0, std::floor(static_cast<double>(key[c]))));
    key[c] = static_cast<float>(s * tiles + tile);
  };
  int64_t first = 0; // the block's first tile
  for (const CellBlock& b : blocks)
  {
    if (b.Cells[0] > 0)
    {
      const int64_t ni = b.Cells[0], nj = std::max(b.Cells[1], 0), nk = std::max(b.Cells[2], 0);
      const int64_t ti = (ni + e - 1) / e, tj = (nj + e - 1) / e;
      for (int64_t k = 0; k < nk; ++k)
        for (int64_t j = 0; j < nj; ++j)
        {
          const int64_t row = b.First + ni * (j + nj * k);
          const int64_t rowTile = first + ti * (j / e + tj * (k / e));
          for (int64_t i0 = 0, t = rowTile; i0 < ni; i0 += e, ++t)
            for (int64_t i = i0; i < std::min(i0 + e, ni); ++i)
              set(row + i, static_cast<double>(t));
        }
    }
    else
    {
      const int64_t n = std::max<int64_t>(b.Count, 0);
      for (int64_t c0 = 0, t = first; c0 < n; c0 += e3, ++t)
        for (int64_t c = c0; c < std::min(c0 + e3, n); ++c)
          set(b.First + c, static_cast<double>(t));
    }
    first += BlockTiles(b, e);
  }
  return edge;
}

/// Indices 0..n-1 ordered by increasing key (stable).
inline std::vector<int64_t> MinZOrder(const std::vector<float>& key)
{
  std::vector<int64_t> order(key.size());
  std::iota(order.begin(), order.end(), int64_t(0));
  std::stable_sort(
    order.begin(), order.end(), [&key](int64_t a, int64_t b) { return key[a] < key[b]; });
  return order;
}

/// Marks of CycleMarks: a cell outside any cycle, one inside, the last of its cycle.
enum CycleMark : uint8_t
{
  NotInCycle = 0,
  InCycle = 1,
  EndOfCycle = 2
};

/**
 * Strongly connected components of the "in front of" graph (an edge from c to each active
 * neighbour behind it), by Tarjan's algorithm without recursion. component[c] receives the
 * component of each active cell (-1 for inactive ones); returns the number of components.
 */
template <typename Neighbour>
int64_t FrontToBackComponents(int64_t n, const std::vector<uint8_t>& behind,
  const std::vector<uint8_t>& active, Neighbour&& neighbour, std::vector<int64_t>& component)
{
  component.assign(static_cast<size_t>(n), -1);
  std::vector<int64_t> index(static_cast<size_t>(n), -1), low(static_cast<size_t>(n), 0);
  std::vector<int64_t> stack;
  std::vector<uint8_t> onStack(static_cast<size_t>(n), 0);
  std::vector<std::pair<int64_t, int>> calls; // (cell, next face to follow)
  int64_t next = 0, components = 0;
  auto visit = [&](int64_t c)
  {
    index[c] = low[c] = next++;
    stack.push_back(c);
    onStack[c] = 1;
    calls.emplace_back(c, 0);
  };
  for (int64_t s = 0; s < n; ++s)
  {
    if (!active[s] || index[s] >= 0)
      continue;
    visit(s);
    while (!calls.empty())
    {
      const int64_t c = calls.back().first;
      const int f = calls.back().second;
      if (f < 6)
      {
        ++calls.back().second;
        if (!(behind[c] & (1u << f)))
          continue;
        const int64_t m = neighbour(c, f);
        if (m < 0 || !active[m])
          continue;
        if (index[m] < 0)
          visit(m);
        else if (onStack[m])
          low[c] = std::min(low[c], index[m]);
        continue;
      }
      calls.pop_back();
      if (!calls.empty())
      {
        const int64_t parent = calls.back().first;
        low[parent] = std::min(low[parent], low[c]);
      }
      if (low[c] == index[c])
      {
        int64_t m;
        do
        {
          m = stack.back();
          stack.pop_back();
          onStack[m] = 0;
          component[m] = components;
        } while (m != c);
        ++components;
      }
    }
  }
  return components;
}

/// TopologicalOrder's publish callback when nothing reads the order while it is made.
struct NoPublish
{
  void operator()(int64_t) const {}
};

namespace detail
{
/// How often (in cells) the acyclic pass of TopologicalOrder publishes its progress.
constexpr int64_t PublishEvery = 1024;

/// The ready cells of TopologicalOrder, smallest (key, cell) first. With fewer than 2^32
/// cells, an entry is one 64-bit word: the key's bits in an order-preserving form above the
/// cell's index, compared as one integer (the pair of a float and an index took twice the
/// memory and two compares; on a 2.1 M-cell grid this serial pass is about 5% of a frame on
/// two threads). The same total order either way: -0 counts as +0, as in a float compare;
/// keys are finite or infinite (a NaN key has no place in either order).
template <bool Packed>
class ReadyCells
{
public:
  void Push(float key, int64_t c)
  {
    if constexpr (Packed)
      this->Heap.push((static_cast<uint64_t>(OrderBits(key)) << 32) | static_cast<uint64_t>(c));
    else
      this->Heap.push(std::pair<float, int64_t>(key, c));
  }
  bool Empty() const { return this->Heap.empty(); }
  int64_t Pop()
  {
    int64_t c;
    if constexpr (Packed)
      c = static_cast<int64_t>(this->Heap.top() & 0xffffffffu);
    else
      c = this->Heap.top().second;
    this->Heap.pop();
    return c;
  }
  /// Unsigned integers in the order of the floats (finite or infinite; -0 as +0).
  static uint32_t OrderBits(float key)
  {
    const float k = key + 0.f; // -0 + 0 = +0
    uint32_t u;
    std::memcpy(&u, &k, sizeof(u));
    return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
  }

private:
  using Entry = std::conditional_t<Packed, uint64_t, std::pair<float, int64_t>>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> Heap;
};

/// The acyclic pass of TopologicalOrder, which also counts the active cells (count): order and
/// cycle are sized to count and filled from the front, publish(k) told at least every
/// PublishEvery cells that the first k are final. Returns the cells placed (count when there
/// is no cycle; fewer when the rest wait on one).
template <bool Packed, typename Neighbour, typename Publish>
int64_t AcyclicOrder(int64_t n, const std::vector<float>& key, const std::vector<uint8_t>& front,
  const std::vector<uint8_t>& behind, const std::vector<uint8_t>& active, Neighbour& neighbour,
  std::vector<int64_t>& order, std::vector<uint8_t>& cycle, int64_t& count, Publish& publish,
  std::vector<uint8_t>& waiting)
{
  waiting.assign(static_cast<size_t>(n), 0); // in-degree, <= 6
  ReadyCells<Packed> ready;
  count = 0;
  for (int64_t c = 0; c < n; ++c)
  {
    if (!active[c])
      continue;
    ++count;
    int d = 0;
    for (int f = 0; f < 6; ++f)
    {
      if (!(front[c] & (1u << f)))
        continue;
      const int64_t m = neighbour(c, f);
      d += m >= 0 && active[m] ? 1 : 0;
    }
    waiting[c] = static_cast<uint8_t>(d);
    if (d == 0)
      ready.Push(key[c], c);
  }
  // Sized before anything is published: the cells' places are then only written.
  order.resize(static_cast<size_t>(count));
  cycle.assign(static_cast<size_t>(count), NotInCycle);
  int64_t placed = 0;
  while (!ready.Empty())
  {
    const int64_t c = ready.Pop();
    order[static_cast<size_t>(placed++)] = c;
    if (placed % PublishEvery == 0)
      publish(placed);
    for (int f = 0; f < 6; ++f)
    {
      if (!(behind[c] & (1u << f)))
        continue;
      const int64_t m = neighbour(c, f);
      if (m < 0 || !active[m] || waiting[m] == 0)
        continue;
      if (--waiting[m] == 0)
        ready.Push(key[m], m);
    }
  }
  return placed;
}
} // namespace detail

/**
 * Topological visibility order of n cells with up to 6 faces each. neighbour(c, f) is the cell
 * across face f of c or -1, asked only for faces whose bit is set in front[c] or behind[c];
 * front[c] has bit f set when that neighbour is in front of c (nearer
 * the viewer), behind[c] when it is behind (neither on an edge-on face). The two must agree
 * between the two cells of a face. Cells with active[c] == 0 are left out; order receives the
 * active cells front to back, ready cells nearest (smallest key) first.
 *
 * Visibility cycles (cells each partly in front of the next, around a loop) have no order.
 * The cells that are not behind one come first, as above, until only cells waiting on a cycle
 * are left; of those, the strongly connected components of the relation become the units of
 * the order (a component after every component in front of it, ready ones by their smallest
 * key); the cells of a component of more than one cell come out together, by key, and
 * cycle[p] marks them (InCycle, the last one EndOfCycle) so that a renderer can composite their
 * ray segments in depth order per pixel (CellRenderer's deferred mode). Returns the number of
 * cells in cycles.
 *
 * order and cycle are sized to the number of active cells before the first cell is placed and
 * then only written, front first: publish(k), when given, is called from this thread whenever
 * the first k entries of both are final (at least every 1024 cells while no cycle is met, with
 * the count of active cells at the end), so that another thread may read that many while the
 * rest is being made (with its own synchronisation: publish must release what it hands over).
 */
template <typename Neighbour, typename Publish = NoPublish>
int64_t TopologicalOrder(int64_t n, const std::vector<float>& key,
  const std::vector<uint8_t>& front, const std::vector<uint8_t>& behind,
  const std::vector<uint8_t>& active, Neighbour&& neighbour, std::vector<int64_t>& order,
  std::vector<uint8_t>& cycle, Publish&& publish = Publish())
{
  int64_t count = 0;
  std::vector<uint8_t> waiting;
  const int64_t placed = n <= int64_t(0xffffffff)
    ? detail::AcyclicOrder<true>(
        n, key, front, behind, active, neighbour, order, cycle, count, publish, waiting)
    : detail::AcyclicOrder<false>(
        n, key, front, behind, active, neighbour, order, cycle, count, publish, waiting);
  if (placed == count)
  {
    publish(count);
    return 0;
  }

  // A cycle: the cells left over by their components (the common acyclic case above costs no
  // more). Those are the active cells still waiting (every cell whose count reached 0 was
  // placed; inactive ones count 0): waiting becomes the rest's activity.
  for (int64_t c = 0; c < n; ++c)
    waiting[c] = waiting[c] > 0 ? 1 : 0;
  const std::vector<uint8_t>& rest = waiting;
  std::vector<int64_t> component;
  const int64_t nc = FrontToBackComponents(n, behind, rest, neighbour, component);
  std::vector<int64_t> start(static_cast<size_t>(nc) + 1, 0),
    members(static_cast<size_t>(count - placed));
  std::vector<int> inDegree(static_cast<size_t>(nc), 0);
  std::vector<float> componentKey(static_cast<size_t>(nc), std::numeric_limits<float>::infinity());
  for (int64_t c = 0; c < n; ++c)
  {
    if (!rest[c])
      continue;
    const int64_t k = component[c];
    ++start[k + 1];
    componentKey[k] = std::min(componentKey[k], key[c]);
    for (int f = 0; f < 6; ++f)
    {
      if (!(behind[c] & (1u << f)))
        continue;
      const int64_t m = neighbour(c, f);
      if (m >= 0 && rest[m] && component[m] != k)
        ++inDegree[component[m]];
    }
  }
  for (int64_t k = 0; k < nc; ++k)
    start[k + 1] += start[k];
  {
    std::vector<int64_t> fill(start.begin(), start.end() - 1);
    for (int64_t c = 0; c < n; ++c)
      if (rest[c])
        members[fill[component[c]]++] = c;
  }
  using Entry = std::pair<float, int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> readyComponents;
  for (int64_t k = 0; k < nc; ++k)
    if (inDegree[k] == 0)
      readyComponents.push(Entry(componentKey[k], k));
  int64_t inCycles = 0;
  size_t at = static_cast<size_t>(placed);
  while (!readyComponents.empty())
  {
    const int64_t k = readyComponents.top().second;
    readyComponents.pop();
    const auto first = members.begin() + start[k], last = members.begin() + start[k + 1];
    std::stable_sort(first, last, [&key](int64_t a, int64_t b) { return key[a] < key[b]; });
    const int64_t size = start[k + 1] - start[k];
    inCycles += size > 1 ? size : 0;
    for (auto it = first; it != last; ++it)
    {
      order[at] = *it;
      cycle[at++] = size == 1 ? NotInCycle : (it + 1 == last ? EndOfCycle : InCycle);
      for (int f = 0; f < 6; ++f)
      {
        if (!(behind[*it] & (1u << f)))
          continue;
        const int64_t m = neighbour(*it, f);
        if (m >= 0 && rest[m] && component[m] != k && --inDegree[component[m]] == 0)
          readyComponents.push(Entry(componentKey[component[m]], component[m]));
      }
    }
  }
  publish(count);
  return inCycles;
}

/// Face f of a structured cell: 0 -i, 1 +i, 2 -j, 3 +j, 4 -k, 5 +k. One integer division at
/// most, only what face f needs (the visibility order asks about six times a cell; with three
/// divisions each, the warped 64^3 frame's sort phase took 37 instead of 33 ms).
inline int64_t StructuredNeighbour(const int cells[3], int64_t c, int f)
{
  const int64_t ni = cells[0], nij = static_cast<int64_t>(cells[0]) * cells[1];
  switch (f)
  {
    case 0:
      return c % ni > 0 ? c - 1 : -1;
    case 1:
      return c % ni + 1 < ni ? c + 1 : -1;
    case 2:
      return c % nij >= ni ? c - ni : -1; // j > 0
    case 3:
      return c % nij + ni < nij ? c + ni : -1; // j + 1 < cells[1]
    case 4:
      return c >= nij ? c - nij : -1; // k > 0
    default:
      return c + nij < nij * cells[2] ? c + nij : -1; // k + 1 < cells[2]
  }
}

/**
 * The faces of plane `plane` of axis `axis` (1 <= plane < cells along axis) of StructuredFaceOrder:
 * each decided by the plane of its corners oriented along the lower cell's edges that cross it,
 * or-ed into the masks of the cells on its two sides (planes plane - 1 and plane of cells), and
 * of no other: planes two apart touch disjoint cells and may be decided at once.
 */
template <typename PointFn>
void StructuredFacePlane(const int dims[3], PointFn&& point, const ViewPoint& view, uint8_t* front,
  uint8_t* behind, int axis, int plane)
{
  const int cells[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  const int64_t stride =
    axis == 0 ? 1 : (axis == 1 ? cells[0] : static_cast<int64_t>(cells[0]) * cells[1]);
  const uint8_t up = static_cast<uint8_t>(1u << (2 * axis + 1)),
                down = static_cast<uint8_t>(1u << (2 * axis));
  int idx[3];
  auto at = [&](int p, int ia, int ib)
  {
    idx[axis] = p;
    idx[a] = ia;
    idx[b] = ib;
    return point(idx[0], idx[1], idx[2]);
  };
  for (int jb = 0; jb < cells[b]; ++jb)
  {
    // A face's points at ja + 1 are the next face's at ja: each node read once per row.
    glm::dvec3 q0 = at(plane, 0, jb), q1 = at(plane, 0, jb + 1), r0 = at(plane - 1, 0, jb),
               r1 = at(plane - 1, 0, jb + 1);
    for (int ja = 0; ja < cells[a]; ++ja)
    {
      const glm::dvec3 p00 = q0, p01 = q1, p10 = at(plane, ja + 1, jb),
                       p11 = at(plane, ja + 1, jb + 1);
      const glm::dvec3 l10 = at(plane - 1, ja + 1, jb), l11 = at(plane - 1, ja + 1, jb + 1);
      const glm::dvec3 along = (p00 - r0) + (p10 - l10) + (p11 - l11) + (p01 - r1);
      q0 = p10;
      q1 = p11;
      r0 = l10;
      r1 = l11;
      const double side = view.FaceSide(p00, p10, p11, p01, along);
      int ci[3];
      ci[axis] = plane - 1;
      ci[a] = ja;
      ci[b] = jb;
      const int64_t low =
        ci[0] + static_cast<int64_t>(cells[0]) * (ci[1] + static_cast<int64_t>(cells[1]) * ci[2]);
      const int64_t high = low + stride;
      if (side > 0.0) // viewer on the high side: high is in front of low
      {
        front[low] |= up;
        behind[high] |= down;
      }
      else if (side < 0.0)
      {
        behind[low] |= up;
        front[high] |= down;
      }
    }
  }
}

/// The planes of axis with parity `parity` for StructuredFacePlane: count of them, the i-th
/// (i < count) being StructuredFacePlaneAt(parity, i).
inline int StructuredFacePlanes(const int dims[3], int axis, int parity)
{
  return std::max(0, (dims[axis] - 1 - parity) / 2); // planes 1 .. cells - 1
}
/// The i-th plane of parity `parity` (StructuredFacePlanes).
inline int StructuredFacePlaneAt(int parity, int i)
{
  return 1 + parity + 2 * i;
}

/**
 * Front/behind face masks of the cells of a structured grid of dims[0] x dims[1] x dims[2]
 * points, point(i, j, k) its positions, or-ed into front[c] and behind[c] (one per cell, cells
 * numbered i fastest). Each interior face is decided once (StructuredFacePlane).
 */
template <typename PointFn>
void StructuredFaceOrder(
  const int dims[3], PointFn&& point, const ViewPoint& view, uint8_t* front, uint8_t* behind)
{
  for (int axis = 0; axis < 3; ++axis)
    for (int plane = 1; plane < dims[axis] - 1; ++plane)
      StructuredFacePlane(dims, point, view, front, behind, axis, plane);
}

/// StructuredFaceOrder into front and behind, resized to the cell count and cleared first.
template <typename PointFn>
void StructuredFaceOrder(const int dims[3], PointFn&& point, const ViewPoint& view,
  std::vector<uint8_t>& front, std::vector<uint8_t>& behind)
{
  const int64_t n = static_cast<int64_t>(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1);
  front.assign(static_cast<size_t>(n), 0);
  behind.assign(static_cast<size_t>(n), 0);
  StructuredFaceOrder(dims, std::forward<PointFn>(point), view, front.data(), behind.data());
}

} // namespace bv

#endif
