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
 */
#ifndef vtkBezierVolumeGridNodes_h
#define vtkBezierVolumeGridNodes_h

#include "vtkBezierVolumeFiltersModule.h" // For export macro
#include "vtkType.h"                      // For vtkIdType

#include <cstddef> // For size_t
#include <cstdint> // For uint8_t
#include <vector>  // For std::vector

class vtkDataArray;
class vtkObject;
class vtkStructuredGrid;

class VTKBEZIERVOLUMEFILTERS_EXPORT vtkBezierVolumeGridNodes
{
public:
  /**
   * Gathers grid and arrays. Returns false (after an error message on reporter) when the grid
   * cannot hold any cell.
   */
  bool Initialize(
    vtkStructuredGrid* grid, const std::vector<vtkDataArray*>& arrays, vtkObject* reporter);

  const int* GetDimensions() const { return this->Dimensions; }
  int GetNumberOfChannels() const { return this->NumberOfChannels; }
  vtkIdType GetNumberOfCells() const;
  vtkIdType GetNumberOfSkippedCells() const { return this->SkippedCells; }
  vtkIdType GetNumberOfInvertedCells() const { return this->InvertedCells; }

  /// Channels of node (i, j, k), indices relative to the grid's extent.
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

private:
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
