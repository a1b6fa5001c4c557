// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvCatmullRom.h
 * @brief Catmull-Rom -> cubic Bezier control points, separably per grid axis (VTK-free core).
 *
 * Bethel 1993, eq. 1: the tangent at node i is D_i = beta/2 (P_{i+1} - P_{i-1}); eq. 2: the segment
 * i -> i+1 has Bezier points P_i, P_i + D_i/3, P_{i+1} - D_{i+1}/3, P_{i+1}. Applying this 1-D
 * operator along i, then j, then k gives the paper's face (d2f/dudv) and interior (d3f/dudvdw)
 * points (with the sign of its cross term corrected) and a control lattice shared between cells.
 *
 * Everything here works on a window of four nodes P_{s-1}, P_s, P_{s+1}, P_{s+2} around the
 * segment s -> s+1, with flags telling whether P_{s-1} and P_{s+2} exist (inside the grid and not
 * blanked). The tangent at a node depends only on that node's neighbours, so the two segments that
 * share a node compute the same tangent: C1 across cells. Where a neighbour is missing the
 * tangent is one-sided: second order (-3P_s + 4P_{s+1} - P_{s+2})/2 when two nodes exist on the
 * other side, first order otherwise; both reproduce affine functions exactly, so boundary cells do.
 */
#ifndef bvCatmullRom_h
#define bvCatmullRom_h

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace bv
{

/// Documented range of the tension beta; 1 is plain Catmull-Rom, 0 gives zero tangents.
constexpr double MinimumTension = 0.0;
constexpr double MaximumTension = 2.0;

/**
 * Shape-preserving (Fritsch-Carlson style) tangent limit: the tangent is zeroed at a local
 * extremum and bounded by 3x the adjacent chords, so the Bezier inner points stay between the
 * segment's end values and, by the convex hull, the curve stays inside the neighbour range.
 */
inline double LimitTangent(double d, const double* chords, int nChords)
{
  for (int c = 0; c < nChords; ++c)
  {
    if (d * chords[c] <= 0.0)
    {
      return 0.0;
    }
  }
  double bound = 3.0 * std::fabs(chords[0]);
  for (int c = 1; c < nChords; ++c)
  {
    bound = std::min(bound, 3.0 * std::fabs(chords[c]));
  }
  return std::copysign(std::min(std::fabs(d), bound), d);
}

/**
 * The 1-D operator on one channel: four window values -> four Bezier values of segment s.
 * With limit, each tangent is passed through LimitTangent (the data limiter; not for geometry).
 */
inline void SegmentBezier(
  const double v[4], bool hasLeft, bool hasRight, double beta, bool limit, double out[4])
{
  // Tangents at P_s and P_{s+1} (v = P_{s-1} .. P_{s+2}): central differences (eq. 1) where
  // both neighbours exist, else second-order one-sided, else the only chord; the inner Bezier
  // points are the ends plus or minus a third of them (eq. 2).
  double d0 = hasLeft ? 0.5 * beta * (v[2] - v[0])
    : hasRight        ? beta * (-1.5 * v[1] + 2.0 * v[2] - 0.5 * v[3])
                      : beta * (v[2] - v[1]);
  double d1 = hasRight ? 0.5 * beta * (v[3] - v[1])
    : hasLeft          ? beta * (0.5 * v[0] - 2.0 * v[1] + 1.5 * v[2])
                       : beta * (v[2] - v[1]);
  if (limit)
  {
    const double chordL = v[1] - v[0], chordM = v[2] - v[1], chordR = v[3] - v[2];
    // Chords adjacent to P_s: (s-1,s) if it exists, and (s,s+1).
    double c0[2] = { chordM, chordL };
    d0 = LimitTangent(d0, c0, hasLeft ? 2 : 1);
    double c1[2] = { chordM, chordR };
    d1 = LimitTangent(d1, c1, hasRight ? 2 : 1);
  }
  constexpr double Third = 1.0 / 3.0; // a product, not a division, on this hot path
  out[0] = v[1];
  out[1] = v[1] + d0 * Third;
  out[2] = v[2] - d1 * Third;
  out[3] = v[2];
}

/// Whether limitChannel (may be null) limits a geometry channel (0-2), which the interior
/// path of CellControlPoints does not do: such cells take the general path.
inline bool LimitsGeometry(const uint8_t* limitChannel)
{
  return limitChannel && (limitChannel[0] != 0 || limitChannel[1] != 0 || limitChannel[2] != 0);
}

/**
 * The passes of CellControlPoints' interior path (every node valid, four channels; only the
 * fourth, the data, limited with limitData) on tensors [(a + 4b + 16c) * 4 + ch]: along i
 * (window to alongI) and along j (alongI to alongJ) on the node layers c0 <= c < c1 along k,
 * which depend on those layers alone; then along k, all of alongJ to the control points out.
 */
inline void CentralPasses(double beta, bool limitData, const double* window, double* alongI,
  double* alongJ, int c0, int c1, double* out)
{
  const double half = 0.5 * beta;
  // SegmentBezier's central case along one row of four (first index, stride) from in to o, on
  // the four channels at once, without a branch (the compiler pairs them in vector registers);
  // the limited data channel again after. The points are read before anything is written: the
  // compiler cannot tell the output from the input, and read between the stores it kept part
  // of this scalar.
  auto central = [&](const double* in, double* o, int first, int stride)
  {
    const double* p0 = in + 4 * first;
    const double* p1 = p0 + 4 * stride;
    const double* p2 = p1 + 4 * stride;
    const double* p3 = p2 + 4 * stride;
    double* o0 = o + 4 * first;
    double* o1 = o0 + 4 * stride;
    double* o2 = o1 + 4 * stride;
    double* o3 = o2 + 4 * stride;
    constexpr double Third = 1.0 / 3.0;
    double a[4], b[4], c[4], d[4];
    for (int ch = 0; ch < 4; ++ch)
    {
      a[ch] = p0[ch];
      b[ch] = p1[ch];
      c[ch] = p2[ch];
      d[ch] = p3[ch];
    }
    for (int ch = 0; ch < 4; ++ch)
    {
      o0[ch] = b[ch];
      o1[ch] = b[ch] + half * (c[ch] - a[ch]) * Third;
      o2[ch] = c[ch] - half * (d[ch] - b[ch]) * Third;
      o3[ch] = c[ch];
    }
    if (limitData)
    {
      const double v[4] = { a[3], b[3], c[3], d[3] };
      double r[4];
      SegmentBezier(v, true, true, beta, true, r);
      o1[3] = r[1];
      o2[3] = r[2];
    }
  };
  for (int c = c0; c < c1; ++c)
    for (int b = 0; b < 4; ++b)
      central(window, alongI, 4 * b + 16 * c, 1);
  for (int c = c0; c < c1; ++c)
    for (int A = 0; A < 4; ++A)
      central(alongI, alongJ, A + 16 * c, 4);
  for (int B = 0; B < 4; ++B)
    for (int A = 0; A < 4; ++A)
      central(alongJ, out, A + 4 * B, 16);
}

/**
 * CellControlPoints' interior path kept from cell to cell: the passes along i and j of each
 * node layer along k depend on that layer alone, so a cell next to the kept one along k (the
 * mapper's visibility order goes that way for most cells in many views) keeps three of the
 * four layers of the pass along j, moved along by one, and gathers and computes only its new
 * layer: a quarter of the window and of the passes along i and j, all of the pass along k, the
 * same bits.
 */
struct ControlPointCache
{
  /// The node window and its pass along i: after a move along k only the new layer is
  /// current (the other three are stale and never read).
  double Window[64 * 4];
  double AlongI[64 * 4];
  double AlongJ[64 * 4]; ///< the pass along j, all four layers current
  const void* Source =
    nullptr; ///< the nodes (vtkBezierVolumeGridNodes) of the kept cell; null: none
  int Cell[3] = { 0, 0, 0 };
  double Beta = 0.0;
  bool LimitData = false;

  void Reset() { this->Source = nullptr; }
  /**
   * Whether cell (ci, cj, ck) of source, with the same tension and limiter, is the kept
   * cell's neighbour along k: then step (+1 or -1) says on which side.
   */
  bool NextAlongK(
    const void* source, int ci, int cj, int ck, double beta, bool limitData, int& step) const
  {
    if (!this->Source || source != this->Source || beta != this->Beta ||
      limitData != this->LimitData || ci != this->Cell[0] || cj != this->Cell[1])
      return false;
    step = ck - this->Cell[2];
    return step == 1 || step == -1;
  }
  /// Moves the kept layers of AlongJ by step (+1 or -1) along k; returns the index along k
  /// of the new layer (3 for +1, 0 for -1), which the caller gathers into Window.
  int Move(int step)
  {
    if (step > 0)
      std::memmove(this->AlongJ, this->AlongJ + 64, 3 * 64 * sizeof(double));
    else
      std::memmove(this->AlongJ + 64, this->AlongJ, 3 * 64 * sizeof(double));
    return step > 0 ? 3 : 0;
  }
  /// The passes of layers c0 <= c < c1 and along k into out; keeps them as cell (ci, cj, ck)'s.
  void Finish(const void* source, int ci, int cj, int ck, double beta, bool limitData, int c0,
    int c1, double* out)
  {
    CentralPasses(beta, limitData, this->Window, this->AlongI, this->AlongJ, c0, c1, out);
    this->Source = source;
    this->Cell[0] = ci;
    this->Cell[1] = cj;
    this->Cell[2] = ck;
    this->Beta = beta;
    this->LimitData = limitData;
  }
};

/**
 * Separable construction of one cell's 4x4x4 control tensor from its 4x4x4 node window.
 *
 * window[(a + 4b + 16c) * nc + ch] holds node (s_i-1+a, s_j-1+b, s_k-1+c), channel ch;
 * valid[a + 4b + 16c] says whether that node exists (inside the grid, not blanked). Nodes 1 and
 * 2 of each axis (the cell's corners) must be valid. A node's tangent along an axis uses a
 * neighbour only where the neighbour's whole support is valid (for intermediate passes: every
 * grid node that lattice point was built from), which depends on the lattice point alone, so
 * every cell that shares a control point computes it identically.
 *
 * out[(a + 4b + 16c) * nc + ch] receives control point (a,b,c) (u = i fastest).
 * limitChannel (may be null) flags per channel whether the monotone limiter applies.
 */
inline void CellControlPoints(const double* window, const uint8_t* valid, int nc, double beta,
  const uint8_t* limitChannel, double* out)
{
  // support[axis][a][n]: validity of "node" n along the next axis for lattice index a of a
  // previous axis. Lattice index 0 sits on node 1, 3 on node 2, 1 and 2 need both.
  auto nodeValid = [valid](int a, int b, int c) { return valid[a + 4 * b + 16 * c] != 0; };
  auto supportI = [&](int A, int b, int c)
  {
    if (A == 0)
      return nodeValid(1, b, c);
    if (A == 3)
      return nodeValid(2, b, c);
    return nodeValid(1, b, c) && nodeValid(2, b, c);
  };
  auto supportIJ = [&](int A, int B, int c)
  {
    if (B == 0)
      return supportI(A, 1, c);
    if (B == 3)
      return supportI(A, 2, c);
    return supportI(A, 1, c) && supportI(A, 2, c);
  };

  // The passes' intermediate tensors: on the stack for up to 8 channels.
  constexpr int StackChannels = 8;
  double stack[2 * 64 * StackChannels];
  std::vector<double> heap;
  double* p1 = stack;
  if (nc > StackChannels)
  {
    heap.resize(2 * 64 * static_cast<size_t>(nc));
    p1 = heap.data();
  }
  double* p2 = p1 + 64 * nc;
  // One row of four along an axis (first index, stride) from in to out, every channel.
  auto row = [&](const double* in, double* o, int first, int stride, bool left, bool right)
  {
    double v[4], r[4];
    for (int ch = 0; ch < nc; ++ch)
    {
      for (int t = 0; t < 4; ++t)
        v[t] = in[(first + t * stride) * nc + ch];
      SegmentBezier(v, left, right, beta, limitChannel && limitChannel[ch], r);
      for (int t = 0; t < 4; ++t)
        o[(first + t * stride) * nc + ch] = r[t];
    }
  };
  // Every node valid (a cell away from the grid's boundary and blanking), four channels, the
  // geometry not limited: each row's tangents are central (CentralPasses).
  if (nc == 4 && std::all_of(valid, valid + 64, [](uint8_t f) { return f != 0; }) &&
    !LimitsGeometry(limitChannel))
  {
    CentralPasses(beta, limitChannel && limitChannel[3], window, p1, p2, 0, 4, out);
    return;
  }
  // Pass 1 along i: rows (b, c) of the window; pass 2 along j; pass 3 along k.
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      row(window, p1, 4 * b + 16 * c, 1, nodeValid(0, b, c), nodeValid(3, b, c));
  for (int c = 0; c < 4; ++c)
    for (int A = 0; A < 4; ++A)
      row(p1, p2, A + 16 * c, 4, supportI(A, 0, c), supportI(A, 3, c));
  for (int B = 0; B < 4; ++B)
    for (int A = 0; A < 4; ++A)
      row(p2, out, A + 4 * B, 16, supportIJ(A, B, 0), supportIJ(A, B, 3));
}

/**
 * Gathers the node window of cell (ci, cj, ck) of a dims[0] x dims[1] x dims[2] grid through
 * nodeValues(i, j, k, out) (all nc channels of a node at once) and nodeOk(i, j, k), then
 * builds its control tensor. Nothing outside the grid is read. Returns false when a corner of
 * the cell is not valid.
 */
template <typename ValuesFn, typename ValidFn>
bool GridCellControlPointsOfNodes(const int dims[3], int ci, int cj, int ck, int nc, double beta,
  const uint8_t* limitChannel, ValuesFn&& nodeValues, ValidFn&& nodeOk, double* out,
  std::vector<double>& scratch)
{
  uint8_t valid[64];
  // The cell's corners first: a cell with an invalid one is not built.
  for (int c = 1; c <= 2; ++c)
    for (int b = 1; b <= 2; ++b)
      for (int a = 1; a <= 2; ++a)
      {
        const int i = ci - 1 + a, j = cj - 1 + b, k = ck - 1 + c;
        if (!(i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2] &&
              nodeOk(i, j, k)))
          return false;
      }
  scratch.resize(64 * static_cast<size_t>(nc));
  for (int c = 0; c < 4; ++c)
  {
    const int k = ck - 1 + c;
    for (int b = 0; b < 4; ++b)
    {
      const int j = cj - 1 + b;
      for (int a = 0; a < 4; ++a)
      {
        const int i = ci - 1 + a;
        const int w = a + 4 * b + 16 * c;
        const bool inside = i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2];
        valid[w] = inside && nodeOk(i, j, k);
        double* node = &scratch[static_cast<size_t>(w) * nc];
        if (valid[w])
          nodeValues(i, j, k, node);
        else
          std::fill(node, node + nc, 0.0);
      }
    }
  }
  CellControlPoints(scratch.data(), valid, nc, beta, limitChannel, out);
  return true;
}

/// GridCellControlPointsOfNodes through nodeValue(i, j, k, ch), one channel at a time.
template <typename ValueFn, typename ValidFn>
bool GridCellControlPoints(const int dims[3], int ci, int cj, int ck, int nc, double beta,
  const uint8_t* limitChannel, ValueFn&& nodeValue, ValidFn&& nodeOk, double* out,
  std::vector<double>& scratch)
{
  auto values = [&](int i, int j, int k, double* node)
  {
    for (int ch = 0; ch < nc; ++ch)
      node[ch] = nodeValue(i, j, k, ch);
  };
  return GridCellControlPointsOfNodes(
    dims, ci, cj, ck, nc, beta, limitChannel, values, nodeOk, out, scratch);
}

/// Number of lattice points along an axis of n grid nodes for degree 3: 3(n-1)+1.
inline int LatticeSize(int n)
{
  return 3 * (n - 1) + 1;
}

} // namespace bv

#endif
