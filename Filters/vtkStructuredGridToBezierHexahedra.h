// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkStructuredGridToBezierHexahedra
 * @brief   Curvilinear grid -> tricubic Bezier hexahedra (Catmull-Rom, tension beta).
 *
 * Each hexahedral cell of a vtkStructuredGrid becomes a cubic triparametric Bezier solid whose
 * 64 control points come from the grid by the Catmull-Rom formulation (Bethel 1993, section
 * 2.1, eqs. 1-2), applied separably along i, j and k, so shape and data are C1 across cells
 * (C0 only next to blanked or non-finite nodes, and for data with the monotone limiter).
 *
 * - Output: a vtkUnstructuredGrid of VTK_BEZIER_HEXAHEDRON (Degree 3, the default) with the
 *   "HigherOrderDegrees" cell array (3, 3, 3) and points in VTK's order
 *   (vtkHigherOrderHexahedron::PointIndexFromIJK), so VTK's own vtkBezierHexahedron evaluates
 *   them; or, with Degree 1, trilinear VTK_HEXAHEDRON cells on the grid's own nodes.
 * - Control points are shared between neighbouring cells: one lattice of
 *   (3Ni-2)(3Nj-2)(3Nk-2) points (fewer where cells are skipped), a conforming mesh.
 * - Every selected point-data array gets control values by the same operator (any number of
 *   components); cell data is copied to each output cell; field data is passed.
 *   UseMonotoneLimiter keeps each data channel within the range of the cell's corner values.
 * - Boundaries read nothing outside the grid (one-sided tangents that reproduce affine
 *   functions exactly). Ghost points serve as real neighbours; ghost cells are not emitted, so
 *   pieces computed separately meet C1 and without duplicates. One ghost level is requested.
 * - Blanked points (vtkGhostType HIDDENPOINT, e.g. PLOT3D IBlank) and points with NaN or
 *   infinite coordinates or data: the cells touching them are not emitted and no tangent reaches
 *   across them; the count is reported once. Hidden cells are not emitted. Inverted or
 *   zero-volume cells are kept and counted in a warning.
 * - Composite inputs (e.g. the PLOT3D reader's multiblock) are processed block by block.
 *
 * The work is multithreaded with vtkSMPTools (see vtkBezierVolumeThreads), reports progress and
 * honours AbortExecute.
 */
#ifndef vtkStructuredGridToBezierHexahedra_h
#define vtkStructuredGridToBezierHexahedra_h

#include "vtkBezierVolumeFiltersModule.h" // For export macro
#include "vtkUnstructuredGridAlgorithm.h"

class vtkDataArraySelection;

class VTKBEZIERVOLUMEFILTERS_EXPORT vtkStructuredGridToBezierHexahedra
  : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkStructuredGridToBezierHexahedra* New();
  vtkTypeMacro(vtkStructuredGridToBezierHexahedra, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Tension beta of the Catmull-Rom tangents D_i = beta/2 (P_{i+1} - P_{i-1}) (eq. 1), in
   * [0, 2]. Default 1 (plain Catmull-Rom). 0 gives zero tangents (flat, C1 but not smooth);
   * values above 1 give fuller curves; beyond 2 even affine data would loop.
   */
  vtkSetClampMacro(Tension, double, 0.0, 2.0);
  vtkGetMacro(Tension, double);
  ///@}

  ///@{
  /**
   * Polynomial degree of the output cells: 3 (default) for tricubic Bezier hexahedra with 64
   * control points, 1 for trilinear VTK_HEXAHEDRON cells. Other values are rounded to the
   * nearest of these (2 becomes 3).
   */
  virtual void SetDegree(int degree);
  vtkGetMacro(Degree, int);
  ///@}

  ///@{
  /**
   * Keep every data channel inside the range of the neighbouring grid values (a shape
   * preserving limit on the tangents), so the tricubic data invents no extrema near shocks.
   * Geometry is never limited. Default off.
   */
  vtkSetMacro(UseMonotoneLimiter, bool);
  vtkGetMacro(UseMonotoneLimiter, bool);
  vtkBooleanMacro(UseMonotoneLimiter, bool);
  ///@}

  /**
   * Which point-data arrays are converted. While the selection names no array (the default)
   * every array is converted; once it names arrays, only the enabled ones are (as ParaView's
   * array list sets it). Arrays that are not converted are not passed to the output.
   */
  vtkGetObjectMacro(PointDataArraySelection, vtkDataArraySelection);

  ///@{
  /**
   * Statistics of the last executed grid (the last block of a composite input): cells skipped
   * because they touch a blanked, NaN or infinite point; cells kept although inverted or of zero
   * volume.
   */
  vtkGetMacro(NumberOfSkippedCells, vtkIdType);
  vtkGetMacro(NumberOfInvertedCells, vtkIdType);
  ///@}

  vtkMTimeType GetMTime() override;

protected:
  vtkStructuredGridToBezierHexahedra();
  ~vtkStructuredGridToBezierHexahedra() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Tension;
  int Degree;
  bool UseMonotoneLimiter;
  vtkDataArraySelection* PointDataArraySelection;
  vtkIdType NumberOfSkippedCells;
  vtkIdType NumberOfInvertedCells;

private:
  vtkStructuredGridToBezierHexahedra(const vtkStructuredGridToBezierHexahedra&) = delete;
  void operator=(const vtkStructuredGridToBezierHexahedra&) = delete;
};

#endif
