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
 *   caught in cycles are detected and counted: when no cell is ready, the nearest cell not yet
 *   emitted is forced, so the cycle's cells come out in depth order among themselves.
 */
#ifndef bvVisibility_h
#define bvVisibility_h

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <queue>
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

/// Indices 0..n-1 ordered by increasing key (stable).
inline std::vector<int64_t> MinZOrder(const std::vector<float>& key)
{
  std::vector<int64_t> order(key.size());
  std::iota(order.begin(), order.end(), int64_t(0));
  std::stable_sort(
    order.begin(), order.end(), [&key](int64_t a, int64_t b) { return key[a] < key[b]; });
  return order;
}

/**
 * Topological visibility order of n cells with up to 6 faces each. neighbour(c, f) is the cell
 * across face f of c or -1; front[c] has bit f set when that neighbour is in front of c (nearer
 * the viewer), behind[c] when it is behind (neither on an edge-on face). The two must agree
 * between the two cells of a face. Cells with active[c] == 0 are left out. Returns the number
 * of cells that had to be forced out of cycles; order receives the active cells front to back.
 */
template <typename Neighbour>
int64_t TopologicalOrder(int64_t n, const std::vector<float>& key,
  const std::vector<uint8_t>& front, const std::vector<uint8_t>& behind,
  const std::vector<uint8_t>& active, Neighbour&& neighbour, std::vector<int64_t>& order)
{
  order.clear();
  std::vector<uint8_t> waiting(static_cast<size_t>(n), 0); // in-degree, <= 6
  int64_t count = 0;
  using Entry = std::pair<float, int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> ready;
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
      ready.push(Entry(key[c], c));
  }
  order.reserve(static_cast<size_t>(count));
  std::vector<uint8_t> emitted(static_cast<size_t>(n), 0);
  std::vector<int64_t> byKey; // built on the first cycle only
  size_t cursor = 0;
  int64_t forced = 0;
  while (static_cast<int64_t>(order.size()) < count)
  {
    int64_t c = -1;
    while (!ready.empty() && c < 0)
    {
      const int64_t t = ready.top().second;
      ready.pop();
      if (!emitted[t])
        c = t;
    }
    if (c < 0)
    {
      // A cycle: force the nearest cell not yet emitted.
      if (byKey.empty())
      {
        byKey = MinZOrder(key);
      }
      while (cursor < byKey.size() && (emitted[byKey[cursor]] || !active[byKey[cursor]]))
        ++cursor;
      c = byKey[cursor];
      ++forced;
    }
    emitted[c] = 1;
    order.push_back(c);
    for (int f = 0; f < 6; ++f)
    {
      if (!(behind[c] & (1u << f)))
        continue;
      const int64_t m = neighbour(c, f);
      if (m < 0 || !active[m] || emitted[m] || waiting[m] == 0)
        continue;
      if (--waiting[m] == 0)
        ready.push(Entry(key[m], m));
    }
  }
  return forced;
}

/// Face f of a structured cell: 0 -i, 1 +i, 2 -j, 3 +j, 4 -k, 5 +k.
inline int64_t StructuredNeighbour(const int cells[3], int64_t c, int f)
{
  const int64_t ni = cells[0], nij = static_cast<int64_t>(cells[0]) * cells[1];
  const int i = static_cast<int>(c % ni), j = static_cast<int>((c / ni) % cells[1]),
            k = static_cast<int>(c / nij);
  switch (f)
  {
    case 0:
      return i > 0 ? c - 1 : -1;
    case 1:
      return i + 1 < cells[0] ? c + 1 : -1;
    case 2:
      return j > 0 ? c - ni : -1;
    case 3:
      return j + 1 < cells[1] ? c + ni : -1;
    case 4:
      return k > 0 ? c - nij : -1;
    default:
      return k + 1 < cells[2] ? c + nij : -1;
  }
}

/**
 * Front/behind face masks of the cells of a structured grid of dims[0] x dims[1] x dims[2]
 * points, point(i, j, k) its positions. Each interior face is decided once, by the plane of its
 * corners oriented along the lower cell's edges that cross it.
 */
template <typename PointFn>
void StructuredFaceOrder(const int dims[3], PointFn&& point, const ViewPoint& view,
  std::vector<uint8_t>& front, std::vector<uint8_t>& behind)
{
  const int cells[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const int64_t n = static_cast<int64_t>(cells[0]) * cells[1] * cells[2];
  front.assign(static_cast<size_t>(n), 0);
  behind.assign(static_cast<size_t>(n), 0);
  for (int axis = 0; axis < 3; ++axis)
  {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    int idx[3];
    for (int plane = 1; plane < cells[axis]; ++plane)
      for (int jb = 0; jb < cells[b]; ++jb)
        for (int ja = 0; ja < cells[a]; ++ja)
        {
          auto at = [&](int p, int da, int db)
          {
            idx[axis] = p;
            idx[a] = ja + da;
            idx[b] = jb + db;
            return point(idx[0], idx[1], idx[2]);
          };
          const glm::dvec3 p00 = at(plane, 0, 0), p10 = at(plane, 1, 0), p11 = at(plane, 1, 1),
                           p01 = at(plane, 0, 1);
          const glm::dvec3 along = (p00 - at(plane - 1, 0, 0)) + (p10 - at(plane - 1, 1, 0)) +
            (p11 - at(plane - 1, 1, 1)) + (p01 - at(plane - 1, 0, 1));
          const double side = view.FaceSide(p00, p10, p11, p01, along);
          int ci[3];
          ci[axis] = plane - 1;
          ci[a] = ja;
          ci[b] = jb;
          const int64_t low = ci[0] +
            static_cast<int64_t>(cells[0]) * (ci[1] + static_cast<int64_t>(cells[1]) * ci[2]);
          const int64_t stride =
            axis == 0 ? 1 : (axis == 1 ? cells[0] : static_cast<int64_t>(cells[0]) * cells[1]);
          const int64_t high = low + stride;
          const uint8_t up = static_cast<uint8_t>(1u << (2 * axis + 1)),
                        down = static_cast<uint8_t>(1u << (2 * axis));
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

} // namespace bv

#endif
