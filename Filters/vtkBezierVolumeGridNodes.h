// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkBezierVolumeGridNodes
 * @brief   A curvilinear grid's nodes as channels (x, y, z, data...) with validity, for
 *          building per-cell Bezier control points.
 *
 * Shared by vtkStructuredGridToBezierHexahedra and the mapper's structured-grid path, so both
 * build identical control points. Initialize() gathers the coordinates and the components of
 * the given point arrays into one double buffer and decides:
 * - which nodes are valid: finite coordinates and data, not blanked (vtkGhostType HIDDENPOINT);
 *   ghost (duplicate) points are valid neighbours;
 * - which cells are emitted: all eight corners valid, not a ghost (DUPLICATECELL) nor a hidden
 *   (HIDDENCELL) cell;
 * - which cells are inverted or of zero volume (Jacobian sign at the centre opposed to the
 *   grid's majority orientation, or zero).
 * Problems with the grid as a whole (empty, fewer than two points along an axis) are reported
 * with vtkErrorWithObjectMacro on the given reporter and make Initialize() return false.
 *
 * InitializeReferences() is the lean variant the mapper uses: the same rules for one scalar
 * (a component or the magnitude of one array), but the node values are read from the grid's
 * arrays on demand instead of copied, so it costs one byte per node and one per cell. Both
 * variants give the same values (NodeValue) and so the same control points.
 */
#ifndef vtkBezierVolumeGridNodes_h
#define vtkBezierVolumeGridNodes_h

#include "vtkBezierVolumeFiltersModule.h" // For export macro
#include "vtkType.h"                      // For vtkIdType

#include <algorithm> // For std::copy
#include <cmath>     // For std::sqrt
#include <cstddef>   // For size_t
#include <cstdint>   // For uint8_t
#include <vector>    // For std::vector

class vtkDataArray;
class vtkObject;
class vtkStructuredGrid;
namespace bv
{
struct ControlPointCache;
}

class VTKBEZIERVOLUMEFILTERS_EXPORT vtkBezierVolumeGridNodes
{
public:
  /**
   * Gathers grid and arrays. Returns false (after an error message on reporter) when the grid
   * cannot hold any cell.
   */
  bool Initialize(
    vtkStructuredGrid* grid, const std::vector<vtkDataArray*>& arrays, vtkObject* reporter);

  /**
   * Lean variant: channels x, y, z and one scalar, component `component` of `scalars` or its
   * magnitude (component < 0), read from the grid on demand. The grid and array must outlive
   * this object's use. Returns false (after an error message on reporter) as Initialize().
   */
  bool InitializeReferences(
    vtkStructuredGrid* grid, vtkDataArray* scalars, int component, vtkObject* reporter);

  /// Bytes held (the node copy of Initialize(), validity of nodes and cells).
  size_t GetMemorySize() const
  {
    return this->Values.capacity() * sizeof(double) + this->NodeValid.capacity() +
      this->CellEmitted.capacity();
  }

  /// Channel ch of node (i, j, k), in either variant.
  double NodeValue(int i, int j, int k, int ch) const
  {
    return this->Value(this->NodeId(i, j, k), ch);
  }
  /// Channels 0-2 of node (i, j, k) (its position: NodeValue for ch 0, 1, 2).
  void NodePosition(int i, int j, int k, double out[3]) const
  {
    const vtkIdType p = this->NodeId(i, j, k);
    if (this->Referenced)
      this->Coordinates.Get3(p, out);
    else
      std::copy_n(&this->Values[static_cast<size_t>(p) * this->NumberOfChannels], 3, out);
  }

  const int* GetDimensions() const { return this->Dimensions; }
  int GetNumberOfChannels() const { return this->NumberOfChannels; }
  vtkIdType GetNumberOfCells() const;
  vtkIdType GetNumberOfSkippedCells() const { return this->SkippedCells; }
  vtkIdType GetNumberOfInvertedCells() const { return this->InvertedCells; }

  /// Channels of node (i, j, k), indices relative to the grid's extent (Initialize() only).
  const double* GetNode(int i, int j, int k) const
  {
    return &this->Values[static_cast<size_t>(this->NodeId(i, j, k)) * this->NumberOfChannels];
  }
  bool IsNodeValid(int i, int j, int k) const
  {
    return this->NodeValid[this->NodeId(i, j, k)] != 0;
  }
  bool IsCellEmitted(int ci, int cj, int ck) const
  {
    return this->CellEmitted[static_cast<size_t>(this->GetInputCellId(ci, cj, ck))] != 0;
  }
  vtkIdType GetInputCellId(int ci, int cj, int ck) const
  {
    return ci +
      static_cast<vtkIdType>(this->Dimensions[0] - 1) *
      (cj + static_cast<vtkIdType>(this->Dimensions[1] - 1) * ck);
  }

  /**
   * The 4x4x4 Bezier control tensor of cell (ci, cj, ck), all channels (layout of bvBernstein.h),
   * by the Catmull-Rom operator with tension beta; limitChannel[ch] != 0 applies the monotone
   * limiter to channel ch. Returns false when the cell has an invalid corner.
   */
  bool CellControlPoints(int ci, int cj, int ck, double beta, const uint8_t* limitChannel,
    double* out, std::vector<double>& scratch) const;

  /**
   * The same control points, the same bits, through a cache (bvCatmullRom.h) of the last cell
   * built through it: where that cell is this one's neighbour along k, the three node layers the
   * two share, already through the passes along i and j, are reused, and only the new layer's
   * 16 nodes are read (for a caller that goes from cell to neighbouring cell, as the mapper's
   * visibility order mostly does along k in many views). Only interior cells (their 4 x 4 x 4
   * window inside the grid and valid) of directly read float or double nodes without a
   * limiter on the geometry take it; other calls are the plain one and leave the cache alone
   * (but for an invalid window, which empties it). Reset the cache whenever the nodes may have
   * changed (it knows them by address only).
   */
  bool CellControlPoints(int ci, int cj, int ck, double beta, const uint8_t* limitChannel,
    double* out, std::vector<double>& scratch, bv::ControlPointCache& cache) const;

  /// Channels 0-3 of the 8 corners of cell (ci, cj, ck), corner (i, j, k) at out[4 (i + 2 j +
  /// 4 k)]: the values of NodeValue, the node ids worked out once and referenced float or
  /// double arrays read directly.
  void CellCorners(int ci, int cj, int ck, double out[32]) const;

private:
  // Typed read access to one array (float and double without virtual calls).
  struct Source
  {
    const float* F = nullptr;
    const double* D = nullptr;
    vtkDataArray* A = nullptr;
    int Components = 1;
    void Set(vtkDataArray* a);
    double Get(vtkIdType p, int c) const
    {
      const size_t at = static_cast<size_t>(p) * this->Components + c;
      return this->F ? this->F[at] : (this->D ? this->D[at] : this->ComponentOf(p, c));
    }
    /// Components 0-2 of tuple p.
    void Get3(vtkIdType p, double* out) const
    {
      const size_t at = static_cast<size_t>(p) * this->Components;
      if (this->F)
      {
        out[0] = this->F[at];
        out[1] = this->F[at + 1];
        out[2] = this->F[at + 2];
      }
      else if (this->D)
      {
        out[0] = this->D[at];
        out[1] = this->D[at + 1];
        out[2] = this->D[at + 2];
      }
      else
      {
        for (int c = 0; c < 3; ++c)
          out[c] = this->ComponentOf(p, c);
      }
    }
    double ComponentOf(vtkIdType p, int c) const;
  };
  double Value(vtkIdType p, int ch) const
  {
    if (!this->Referenced)
    {
      return this->Values[static_cast<size_t>(p) * this->NumberOfChannels + ch];
    }
    if (ch < 3)
    {
      return this->Coordinates.Get(p, ch);
    }
    if (this->Component >= 0)
    {
      return this->Scalars.Get(p, this->Component);
    }
    double s = 0.0;
    for (int c = 0; c < this->Scalars.Components; ++c)
    {
      const double t = this->Scalars.Get(p, c);
      s += t * t;
    }
    return std::sqrt(s);
  }
  /// All channels of node p (as Value(p, ch) for every ch).
  void GatherNode(vtkIdType p, double* node) const
  {
    if (!this->Referenced)
    {
      const double* v = &this->Values[static_cast<size_t>(p) * this->NumberOfChannels];
      std::copy(v, v + this->NumberOfChannels, node);
      return;
    }
    this->Coordinates.Get3(p, node);
    node[3] = this->Value(p, 3);
  }
  // Checks the grid as a whole and sets Dimensions; false after an error message.
  bool CheckGrid(vtkStructuredGrid* grid, vtkObject* reporter);
  // Validity, emitted cells and inverted cells from the node values (both variants).
  void Classify(vtkStructuredGrid* grid);

  bool Referenced = false;
  Source Coordinates, Scalars;
  int Component = 0;

  /// Where the nodes are referenced float or double arrays with one scalar component (the
  /// mapper's input): calls f(readNode), readNode(p, node) writing node p's x, y, z and scalar
  /// read directly, and returns true; false (f not called) otherwise.
  template <typename Function>
  bool WithDirectNodes(Function&& f) const;

  /// Whether the 4 x 4 x 4 node window of cell (ci, cj, ck) lies inside the grid.
  bool WindowInGrid(int ci, int cj, int ck) const
  {
    const int* d = this->Dimensions;
    return ci >= 1 && cj >= 1 && ck >= 1 && ci + 2 < d[0] && cj + 2 < d[1] && ck + 2 < d[2];
  }

  vtkIdType NodeId(int i, int j, int k) const
  {
    return i +
      static_cast<vtkIdType>(this->Dimensions[0]) *
      (j + static_cast<vtkIdType>(this->Dimensions[1]) * k);
  }

  int Dimensions[3] = { 0, 0, 0 };
  int NumberOfChannels = 0;
  std::vector<double> Values;
  std::vector<uint8_t> NodeValid;
  std::vector<uint8_t> CellEmitted;
  vtkIdType SkippedCells = 0;
  vtkIdType InvertedCells = 0;
};

#endif
