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
#include <type_traits>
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

/**
 * SegmentBezier's central case (both neighbours present) along the row of four points
 * in0..in3 to out0..out3, four channels at once, without a branch (the compiler pairs them in
 * vector registers); with limitData the fourth channel again through the limiter. The points
 * are read before anything is written: the compiler cannot tell the output from the input,
 * and read between the stores it kept part of this scalar.
 */
inline void CentralRow(double beta, bool limitData, const double* in0, const double* in1,
  const double* in2, const double* in3, double* out0, double* out1, double* out2, double* out3)
{
  const double half = 0.5 * beta;
  constexpr double Third = 1.0 / 3.0;
  double a[4], b[4], c[4], d[4], inner1[4], inner2[4];
  for (int ch = 0; ch < 4; ++ch)
  {
    a[ch] = in0[ch];
    b[ch] = in1[ch];
    c[ch] = in2[ch];
    d[ch] = in3[ch];
  }
  for (int ch = 0; ch < 4; ++ch)
  {
    inner1[ch] = b[ch] + half * (c[ch] - a[ch]) * Third;
    inner2[ch] = c[ch] - half * (d[ch] - b[ch]) * Third;
  }
  if (limitData)
  {
    const double v[4] = { a[3], b[3], c[3], d[3] };
    double r[4];
    SegmentBezier(v, true, true, beta, true, r);
    inner1[3] = r[1];
    inner2[3] = r[2];
  }
  // Each output's four channels in a loop of its own: the outputs may overlap for all the
  // compiler knows, so interleaved stores would stay scalar.
  for (int ch = 0; ch < 4; ++ch)
    out0[ch] = b[ch];
  for (int ch = 0; ch < 4; ++ch)
    out1[ch] = inner1[ch];
  for (int ch = 0; ch < 4; ++ch)
    out2[ch] = inner2[ch];
  for (int ch = 0; ch < 4; ++ch)
    out3[ch] = c[ch];
}

/**
 * The passes along i and j of CellControlPoints' interior path (every node valid, four
 * channels) on one node layer along k: window, alongI and alongJ hold the layer's 16 points
 * [(a + 4b) * 4 + ch]. They depend on that layer alone.
 */
inline void CentralLayer(
  double beta, bool limitData, const double* window, double* alongI, double* alongJ)
{
  auto row = [&](const double* in, double* out, int first, int stride)
  {
    CentralRow(beta, limitData, in + 4 * first, in + 4 * (first + stride),
      in + 4 * (first + 2 * stride), in + 4 * (first + 3 * stride), out + 4 * first,
      out + 4 * (first + stride), out + 4 * (first + 2 * stride), out + 4 * (first + 3 * stride));
  };
  for (int b = 0; b < 4; ++b)
    row(window, alongI, 4 * b, 1);
  for (int A = 0; A < 4; ++A)
    row(alongI, alongJ, A, 4);
}

/// The pass along k: the four layers' alongJ (CentralLayer) to the control points out.
inline void CentralAlongK(double beta, bool limitData, const double* const alongJ[4], double* out)
{
  for (int p = 0; p < 16; ++p)
    CentralRow(beta, limitData, alongJ[0] + 4 * p, alongJ[1] + 4 * p, alongJ[2] + 4 * p,
      alongJ[3] + 4 * p, out + 4 * p, out + 4 * (p + 16), out + 4 * (p + 32), out + 4 * (p + 48));
}

/**
 * CellControlPoints' interior path kept from cell to cell: the passes along i and j of each
 * node layer along k depend on that layer alone, so a cell next to the one before along k
 * (the mapper's visibility order goes that way for most cells) takes three of its four layers
 * as they are and gathers and computes only the new one: a quarter of the window and of the
 * passes along i and j, all of the pass along k, the same bits. The layers are a ring, layer
 * c of the window in slot (Ring + c) % 4, so nothing is copied.
 */
struct ControlPointCache
{
  double Window[4][16 * 4]; ///< per slot: a node layer's 16 nodes [(a + 4b) * 4 + ch]
  double AlongI[4][16 * 4]; ///< its pass along i
  double AlongJ[4][16 * 4]; ///< then along j
  int Ring = 0;
  const void* Source = nullptr; ///< the grid of the kept cell; null: none kept
  int Cell[3] = { 0, 0, 0 };
  double Beta = 0.0;
  bool LimitData = false;

  void Reset() { this->Source = nullptr; }
  /// The slot of window layer c (0-3 along k).
  int Slot(int c) const { return (this->Ring + c) & 3; }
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
  /// Turns the ring by step (+1 or -1): the slot of the dropped layer becomes that of the
  /// new one (layer 3 for +1, 0 for -1), which the caller fills and computes.
  int Turn(int step)
  {
    this->Ring = (this->Ring + step) & 3;
    return this->Slot(step > 0 ? 3 : 0);
  }
  /// Computes the control points of the layers held (CentralAlongK) into out, and keeps them
  /// as those of cell (ci, cj, ck) of source.
  void Finish(const void* source, int ci, int cj, int ck, double beta, bool limitData, double* out)
  {
    const double* const alongJ[4] = { this->AlongJ[this->Slot(0)], this->AlongJ[this->Slot(1)],
      this->AlongJ[this->Slot(2)], this->AlongJ[this->Slot(3)] };
    CentralAlongK(beta, limitData, alongJ, out);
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
  // geometry not limited: each row's tangents are central (CentralRow), layer by layer along
  // k, then along k.
  if (nc == 4 && std::all_of(valid, valid + 64, [](uint8_t f) { return f != 0; }) &&
    !(limitChannel && (limitChannel[0] || limitChannel[1] || limitChannel[2])))
  {
    const bool limitData = limitChannel && limitChannel[3];
    double alongI[64 * 4], alongJ[64 * 4];
    for (int c = 0; c < 4; ++c)
      CentralLayer(beta, limitData, window + 64 * c, alongI + 64 * c, alongJ + 64 * c);
    const double* const layers[4] = { alongJ, alongJ + 64, alongJ + 128, alongJ + 192 };
    CentralAlongK(beta, limitData, layers, out);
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
