// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkBezierVolumeRepresentation
 * @brief   ParaView's "Bezier Volume" representation: vtkBezierVolumeMapper in a render view.
 *
 * Renders a vtkStructuredGrid (control points built on the fly, tricubic or trilinear), a
 * vtkUnstructuredGrid of Bezier or linear hexahedra, or a composite dataset of them (e.g. the
 * PLOT3D reader's multiblock of a multi-zone grid; all blocks are drawn together, in one
 * visibility order) with vtkBezierVolumeMapper. Colour array, lookup table, scalar opacity function
 * and scalar opacity unit distance come from ParaView's colour-map and opacity editors as for its
 * own volume representations (vtkVolumeRepresentation); the mapper's options are forwarded.
 *
 * Parallel: one ghost level is requested upstream so tangents stay continuous across pieces
 * (ghost cells are not drawn); each rank renders its piece and ParaView's ordered compositing
 * blends the pieces using the pieces' non-ghost bounds (USE_BOUNDS_FOR_REDISTRIBUTION), as
 * its image volume representation does. Interactive (LOD) renders use
 * LODImageSampleDistance, still renders ImageSampleDistance. The mapper's progress is
 * forwarded as this representation's progress.
 */
#ifndef vtkBezierVolumeRepresentation_h
#define vtkBezierVolumeRepresentation_h

#include "vtkBezierVolumeRepresentationsModule.h" // For export macro
#include "vtkSmartPointer.h"                      // For vtkSmartPointer
#include "vtkVolumeRepresentation.h"

class vtkBezierVolumeMapper;
class vtkDataObject;

class VTKBEZIERVOLUMEREPRESENTATIONS_EXPORT vtkBezierVolumeRepresentation
  : public vtkVolumeRepresentation
{
public:
  static vtkBezierVolumeRepresentation* New();
  vtkTypeMacro(vtkBezierVolumeRepresentation, vtkVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /// Forwarded to vtkBezierVolumeMapper (see there for ranges and defaults).
  void SetInterpolationMode(int mode);
  void SetTension(double beta);
  void SetUseMonotoneLimiter(int on);
  void SetStepScale(double scale);
  void SetOpacityMode(int mode);
  void SetUseThicknessCorrection(int on);
  void SetGamma(double gamma);
  void SetSortMode(int mode);
  void SetNumberOfThreads(int n);
  ///@}

  ///@{
  /**
   * Image sample distance of still renders, in [0.1, 100], default 1, and of interactive
   * (LOD) renders, in [0.1, 100], default 2.
   */
  vtkSetClampMacro(ImageSampleDistance, double, 0.1, 100.0);
  vtkGetMacro(ImageSampleDistance, double);
  vtkSetClampMacro(LODImageSampleDistance, double, 0.1, 100.0);
  vtkGetMacro(LODImageSampleDistance, double);
  ///@}

  /// The mapper, e.g. for its render statistics.
  vtkBezierVolumeMapper* GetMapper();

protected:
  vtkBezierVolumeRepresentation();
  ~vtkBezierVolumeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

  void UpdateMapperParameters(bool lod);

  vtkSmartPointer<vtkBezierVolumeMapper> Mapper;
  vtkSmartPointer<vtkDataObject> Cache;
  vtkDataObject* CachedInput = nullptr; // identity only, never dereferenced
  vtkMTimeType CachedInputTime = 0;
  double ImageSampleDistance = 1.0;
  double LODImageSampleDistance = 2.0;

private:
  vtkBezierVolumeRepresentation(const vtkBezierVolumeRepresentation&) = delete;
  void operator=(const vtkBezierVolumeRepresentation&) = delete;
};

#endif
