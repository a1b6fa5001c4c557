// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkBezierVolumeSource
 * @brief   Small synthetic curvilinear grids: the paper's three-quarter torus and a warped grid.
 *
 * Built-in datasets for examples and tests, so nothing has to be downloaded:
 * - **Torus** (Bethel 1993, example 1): a square cross-section swept 270 degrees around the z
 *   axis. Dimensions are (radial, height, angular) nodes; the default (2, 2, 4) is the paper's
 *   "three voxels". Scalar: a ramp along the sweep plus a saddle across the section.
 * - **WarpedGrid**: a unit cube whose nodes are displaced by smooth sines (strongly warped for
 *   WarpAmplitude near its maximum). Scalar: a Gaussian blob plus a linear ramp of position.
 *
 * Point data: "Scalars" (1 component) and "Velocity" (3 components, a swirl about z).
 */
#ifndef vtkBezierVolumeSource_h
#define vtkBezierVolumeSource_h

#include "vtkBezierVolumeFiltersModule.h" // For export macro
#include "vtkStructuredGridAlgorithm.h"

class VTKBEZIERVOLUMEFILTERS_EXPORT vtkBezierVolumeSource : public vtkStructuredGridAlgorithm
{
public:
  static vtkBezierVolumeSource* New();
  vtkTypeMacro(vtkBezierVolumeSource, vtkStructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Shapes
  {
    TORUS = 0,
    WARPED_GRID = 1
  };

  ///@{
  /**
   * Which grid to make. Default TORUS.
   */
  vtkSetClampMacro(Shape, int, TORUS, WARPED_GRID);
  vtkGetMacro(Shape, int);
  void SetShapeToTorus() { this->SetShape(TORUS); }
  void SetShapeToWarpedGrid() { this->SetShape(WARPED_GRID); }
  ///@}

  ///@{
  /**
   * Number of grid nodes along i, j, k, each clamped to [2, 1024].
   * Default (2, 2, 4): the paper's three-voxel torus. For the warped grid try (17, 17, 17).
   */
  void SetDimensions(int i, int j, int k);
  void SetDimensions(const int dims[3]) { this->SetDimensions(dims[0], dims[1], dims[2]); }
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /**
   * Displacement amplitude of the warped grid, as a fraction of the cube's edge, in [0, 0.15].
   * Default 0.12. Near the maximum the cells are strongly sheared but still valid (positive
   * Jacobian) for any Dimensions; beyond it fine grids would fold. 0 gives a uniform grid.
   */
  vtkSetClampMacro(WarpAmplitude, double, 0.0, 0.15);
  vtkGetMacro(WarpAmplitude, double);
  ///@}

  /**
   * The analytic scalar field of the current shape at physical point x (what "Scalars" samples
   * at the nodes), for tests that compare against the exact field.
   */
  double EvaluateScalar(const double x[3]) const;

protected:
  vtkBezierVolumeSource();
  ~vtkBezierVolumeSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Shape;
  int Dimensions[3];
  double WarpAmplitude;

private:
  vtkBezierVolumeSource(const vtkBezierVolumeSource&) = delete;
  void operator=(const vtkBezierVolumeSource&) = delete;
};

#endif
