// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkBezierVolumeMapper
 * @brief   Analytic volume rendering of tricubic Bezier hexahedra and curvilinear grids by
 *          sorted 3-D forward differencing and front-to-back compositing (Bethel 1993).
 *
 * Inputs (port 0):
 * - a vtkUnstructuredGrid of VTK_BEZIER_HEXAHEDRON cells (degrees 1 to 3 per axis, from the
 *   HigherOrderDegrees cell array or, without it, uniform degrees from the cell's point count)
 *   and VTK_HEXAHEDRON cells, e.g. the output of vtkStructuredGridToBezierHexahedra; other cell
 *   types are skipped with one warning that says how many; rational weights are ignored;
 * - a vtkStructuredGrid directly: each cell's 64 control points are built on the fly with the
 *   Catmull-Rom operator of tension Tension (or trilinearly), exactly as the filter builds them,
 *   so memory stays linear in the input;
 * - a composite dataset of these (e.g. the PLOT3D reader's multiblock, or the filter's output
 *   of one): its leaves are rendered together, in one visibility order. Boundary faces of two
 *   cells whose four corners coincide exactly (the interfaces of point-matched blocks, seams of
 *   O- and C-grids) join the two cells as neighbours for the sort. Leaves of other types, or
 *   without the scalars, are skipped with a warning that names them.
 *
 * The scalars are chosen as other VTK volume mappers do (SetInputArrayToProcess(0, ...) if set,
 * else ScalarMode and SelectScalarArray; point data only), one component or the magnitude
 * (VectorMode, VectorComponent). Colour and opacity come from the vtkVolumeProperty (colour
 * transfer function or grey, scalar opacity, ScalarOpacityUnitDistance) sampled into a table over
 * the scalar range; shading and gradient opacity are not applied.
 *
 * Per cell (the window-free core, bvCellRenderer.h): orientation so that sheets face the
 * viewer; step counts from the projected control polygons times StepScale; forward differences
 * over sheets, rows and samples; watertight pixel-centre scan conversion of each sheet and of
 * the cell's faces; the ray's path through the cell composited segment by segment with the
 * opacity of OpacityMode:
 * - PHYSICAL (default): 1 - (1 - a)^(ds/u), ds the segment's physical length, u the property's
 *   ScalarOpacityUnitDistance (VTK's convention; fixes the paper's Figure 4 glow);
 * - PER_LAYER: the paper's eq. 8 with n the cell's sheet count; with UseThicknessCorrection its
 *   non-linear transfer function N = Gamma * ln(m), m the smallest cell count along i, j, k
 *   (for unstructured input the cube root of the cell count);
 * - NONE: the raw table opacity per segment.
 *
 * Cells are visited front to back (SortMode): SORT_TOPOLOGICAL (default) orders neighbours
 * through shared faces for the current eye point (structured adjacency, or face adjacency of
 * the unstructured cells' corner points); the cells of a visibility cycle are counted and
 * rendered together, their ray segments composited sorted by depth per pixel (exact);
 * SORT_MIN_Z is the paper's sort by smallest depth.
 *
 * The volume is depth-tested against the opaque geometry already rendered (the z-buffer is
 * read, samples behind it dropped), composited front to back in premultiplied float RGBA with
 * early termination, and drawn through vtkRayCastImageDisplayHelper. The image is computed at
 * the viewport size divided by ImageSampleDistance; AutoAdjustSampleDistances adapts it to the
 * volume's AllocatedRenderTime as VTK's other software mappers do. Work runs on vtkSMPTools
 * threads (screen bands, each composited in visibility order, split between threads as they
 * run out of work; the image does not depend on the threads), reports progress and stops when
 * the render window asks to abort.
 *
 * RenderMethod REFERENCE replaces the forward differences by the reference renderer
 * (bvReferenceIntegrator.h): per pixel, the ray's exact intervals inside every cell by Newton
 * inversion of the cell's map and an adaptive integration of the emission-absorption model to
 * ReferenceTolerance, with the same tables and opacity conventions (PHYSICAL and PER_LAYER;
 * NONE has no continuous limit and renders nothing with an error). It is slow (seconds to
 * minutes) and exists to measure the forward differences' image error.
 *
 * RenderImage() runs the same renderer without any window: camera matrices and a viewport in,
 * float RGBA and depth out.
 *
 * @sa vtkStructuredGridToBezierHexahedra vtkUnstructuredGridVolumeZSweepMapper
 */
#ifndef vtkBezierVolumeMapper_h
#define vtkBezierVolumeMapper_h

#include "vtkAbstractVolumeMapper.h"
#include "vtkBezierVolumeRenderingModule.h" // For export macro

#include <memory> // For std::unique_ptr

class vtkDataObject;
class vtkFloatArray;
class vtkMatrix4x4;
class vtkRayCastImageDisplayHelper;
class vtkRenderWindow;
class vtkTimerLog;
class vtkVolumeProperty;

class VTKBEZIERVOLUMERENDERING_EXPORT vtkBezierVolumeMapper : public vtkAbstractVolumeMapper
{
public:
  static vtkBezierVolumeMapper* New();
  vtkTypeMacro(vtkBezierVolumeMapper, vtkAbstractVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum InterpolationModes
  {
    TRICUBIC = 0,
    TRILINEAR = 1
  };
  enum OpacityModes
  {
    PHYSICAL = 0,
    PER_LAYER = 1,
    NONE = 2
  };
  enum RenderMethods
  {
    FORWARD_DIFFERENCES = 0,
    REFERENCE = 1
  };
  enum SortModes
  {
    SORT_MIN_Z = 0,
    SORT_TOPOLOGICAL = 1
  };
  enum VectorModes
  {
    MAGNITUDE = 0,
    COMPONENT = 1
  };

  ///@{
  /**
   * Structured input only: Catmull-Rom tricubic cells (TRICUBIC, default) or trilinear cells
   * (TRILINEAR). Unstructured input is rendered with the degrees of its cells.
   */
  vtkSetClampMacro(InterpolationMode, int, TRICUBIC, TRILINEAR);
  vtkGetMacro(InterpolationMode, int);
  void SetInterpolationModeToTricubic() { this->SetInterpolationMode(TRICUBIC); }
  void SetInterpolationModeToTrilinear() { this->SetInterpolationMode(TRILINEAR); }
  ///@}

  ///@{
  /**
   * Structured input only: Catmull-Rom tension beta, in [0, 2], default 1 (as the filter).
   */
  vtkSetClampMacro(Tension, double, 0.0, 2.0);
  vtkGetMacro(Tension, double);
  ///@}

  ///@{
  /**
   * Structured input only: keep the data of each cell within its neighbours' range (monotone
   * limiter, as the filter's UseMonotoneLimiter). Default off.
   */
  vtkSetMacro(UseMonotoneLimiter, vtkTypeBool);
  vtkGetMacro(UseMonotoneLimiter, vtkTypeBool);
  vtkBooleanMacro(UseMonotoneLimiter, vtkTypeBool);
  ///@}

  ///@{
  /**
   * The rendering throttle: steps per axis per pixel of projected control polygon, in
   * [0.05, 8], default 1. Below 1 the sheets' micro-quads grow beyond a pixel (faster, coarser
   * shape; never voids, the scan conversion is watertight); above 1 they shrink.
   */
  vtkSetClampMacro(StepScale, double, 0.05, 8.0);
  vtkGetMacro(StepScale, double);
  ///@}

  ///@{
  /**
   * Steps per axis across the part of a cell within the image at most, in [1, 1024], default
   * 256 (bounds the work of cells that cover much of the screen). A cell larger than the image
   * (extreme zoom) gets proportionally more steps within its sheets, so that the part on
   * screen keeps this density, and is tessellated in tiles of which only those over the image
   * are computed; its sheets stay at most this many. The work per cell is then bounded by the
   * pixels it covers, not by its size on screen.
   */
  vtkSetClampMacro(MaximumStepsPerAxis, int, 1, 1024);
  vtkGetMacro(MaximumStepsPerAxis, int);
  ///@}

  ///@{
  /**
   * Skip the cells whose control values all lie where the transfer function's opacity is 0
   * (a Bezier solid's data lie within its control values, so they would composite nothing):
   * the image is the same bit for bit, the work is only that of the visible cells. Default
   * on; off for comparisons. The reference integrator (RenderMethod REFERENCE) never skips.
   */
  vtkSetMacro(SkipTransparentCells, vtkTypeBool);
  vtkGetMacro(SkipTransparentCells, vtkTypeBool);
  vtkBooleanMacro(SkipTransparentCells, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Opacity correction: PHYSICAL (default), PER_LAYER (the paper's eq. 8) or NONE.
   */
  vtkSetClampMacro(OpacityMode, int, PHYSICAL, NONE);
  vtkGetMacro(OpacityMode, int);
  void SetOpacityModeToPhysical() { this->SetOpacityMode(PHYSICAL); }
  void SetOpacityModeToPerLayer() { this->SetOpacityMode(PER_LAYER); }
  void SetOpacityModeToNone() { this->SetOpacityMode(NONE); }
  ///@}

  ///@{
  /**
   * PER_LAYER only: apply the paper's non-linear transfer function, thickness
   * N = Gamma * ln(m). Default off.
   */
  vtkSetMacro(UseThicknessCorrection, vtkTypeBool);
  vtkGetMacro(UseThicknessCorrection, vtkTypeBool);
  vtkBooleanMacro(UseThicknessCorrection, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Gamma of the non-linear transfer function, in [0.01, 100], default 1.
   */
  vtkSetClampMacro(Gamma, double, 0.01, 100.0);
  vtkGetMacro(Gamma, double);
  ///@}

  ///@{
  /**
   * FORWARD_DIFFERENCES (default): the paper's renderer; REFERENCE: the slow exact reference
   * renderer (see the class description).
   */
  vtkSetClampMacro(RenderMethod, int, FORWARD_DIFFERENCES, REFERENCE);
  vtkGetMacro(RenderMethod, int);
  void SetRenderMethodToForwardDifferences() { this->SetRenderMethod(FORWARD_DIFFERENCES); }
  void SetRenderMethodToReference() { this->SetRenderMethod(REFERENCE); }
  ///@}

  ///@{
  /**
   * REFERENCE only: integration error bound of a pixel's premultiplied RGBA for a ray the length
   * of the volume's diagonal, in [1e-7, 0.1], default 1e-4 (0.03 of an 8-bit level).
   */
  vtkSetClampMacro(ReferenceTolerance, double, 1e-7, 0.1);
  vtkGetMacro(ReferenceTolerance, double);
  ///@}

  ///@{
  /**
   * Visibility order: SORT_TOPOLOGICAL (default) or SORT_MIN_Z (the paper's).
   */
  vtkSetClampMacro(SortMode, int, SORT_MIN_Z, SORT_TOPOLOGICAL);
  vtkGetMacro(SortMode, int);
  void SetSortModeToMinZ() { this->SetSortMode(SORT_MIN_Z); }
  void SetSortModeToTopological() { this->SetSortMode(SORT_TOPOLOGICAL); }
  ///@}

  ///@{
  /**
   * Multi-component scalars: MAGNITUDE (default) or one COMPONENT (VectorComponent, clamped to
   * the array's components). Single-component arrays use their component.
   */
  vtkSetClampMacro(VectorMode, int, MAGNITUDE, COMPONENT);
  vtkGetMacro(VectorMode, int);
  void SetVectorModeToMagnitude() { this->SetVectorMode(MAGNITUDE); }
  void SetVectorModeToComponent() { this->SetVectorMode(COMPONENT); }
  vtkSetClampMacro(VectorComponent, int, 0, VTK_INT_MAX);
  vtkGetMacro(VectorComponent, int);
  ///@}

  ///@{
  /**
   * Image sample distance (pixels of the viewport per image pixel), in [0.1, 100], default 1;
   * its bounds when AutoAdjustSampleDistances is on (defaults 1 and 10).
   */
  vtkSetClampMacro(ImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(ImageSampleDistance, float);
  vtkSetClampMacro(MinimumImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(MinimumImageSampleDistance, float);
  vtkSetClampMacro(MaximumImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(MaximumImageSampleDistance, float);
  vtkSetClampMacro(AutoAdjustSampleDistances, vtkTypeBool, 0, 1);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Threads to use, 0 (default) for all cores (vtkSMPTools), in [0, 256].
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 256);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Render statistics of the last render: cells rendered, cells culled (off screen, holding no
   * pixel centre, hidden or behind saturated pixels), cells skipped (invalid, blanked, NaN,
   * unsupported type), cells transparent (skipped by SkipTransparentCells: of zero opacity
   * over their data range), forward-difference samples evaluated, segments composited,
   * redundant sheet hits skipped, cells in visibility cycles, boundary faces joined to another
   * cell's because their corners coincide (between blocks of a composite input or across a
   * seam of one grid; counted when the input cache is built), and milliseconds per phase
   * (setup: input and tables; sort; composite; display). With the topological sort on two
   * threads or more the order is made while the first threads composite it: the sort's time
   * is then within the compositing's, which counts from its first thread's start.
   */
  vtkGetMacro(NumberOfCellsRendered, vtkIdType);
  vtkGetMacro(NumberOfCellsCulled, vtkIdType);
  vtkGetMacro(NumberOfCellsSkipped, vtkIdType);
  vtkGetMacro(NumberOfCellsTransparent, vtkIdType);
  vtkGetMacro(NumberOfSamples, vtkIdType);
  vtkGetMacro(NumberOfSegmentsComposited, vtkIdType);
  vtkGetMacro(NumberOfRedundantSamples, vtkIdType);
  vtkGetMacro(NumberOfCellsInCycles, vtkIdType);
  vtkGetMacro(NumberOfJoinedFaces, vtkIdType);
  vtkGetMacro(SetupTime, double);
  vtkGetMacro(SortTime, double);
  vtkGetMacro(CompositeTime, double);
  vtkGetMacro(DisplayTime, double);
  ///@}

  /**
   * Sets the input: a vtkStructuredGrid, a vtkUnstructuredGrid of (Bezier) hexahedra, or a
   * composite dataset of them.
   */
  void SetInputData(vtkDataObject* input);

  ///@{
  /**
   * Bounds of the input, a dataset or a composite dataset (after updating it).
   */
  double* GetBounds() VTK_SIZEHINT(6) override;
  void GetBounds(double bounds[6]) override { this->vtkAbstractMapper3D::GetBounds(bounds); }
  ///@}

  /**
   * Bytes the mapper keeps beyond its input after a render: the input cache (for structured
   * input one validity byte per node and one per cell; for unstructured input the renderable
   * cells, their degrees, face neighbours and a scalar per point), the world box and data
   * range of each cell's control points (kept across frames) and the per-frame cell state
   * (depth key, screen box, activity, face masks, order). The final image buffers are not
   * counted.
   */
  vtkIdType GetStateMemorySize();

  /**
   * Bytes of the compositing threads' scratch the mapper keeps between renders, apart from
   * GetStateMemorySize: per thread a cell renderer (the per-pixel state of the largest cell
   * box, freed after a render beyond 16 MB) and its stores of faces kept for neighbours (at
   * most about 18 MB), and the rows' cost of the last frame. It depends on the image and the
   * number of threads, not on the cells; kept so that a frame does not allocate and touch it
   * anew (a thread's, unused for more than 8 renders in a row, is freed).
   * ReleaseGraphicsResources frees it.
   */
  vtkIdType GetScratchMemorySize();

  /**
   * Renders the volume into the renderer (called by vtkVolume).
   */
  void Render(vtkRenderer* ren, vtkVolume* vol) override;

  /**
   * Window-free rendering of the input with property: worldToView and projection (view to
   * clip, OpenGL convention, z in [-1, 1]) as vtkCamera gives them, a width x height image.
   * rgba receives width * height premultiplied RGBA tuples (rows bottom up), depth the view
   * depth of the first composited segment (VTK_FLOAT_MAX where none). opaqueDepth, if given,
   * holds per pixel the view depth of opaque geometry (samples behind it are dropped). Returns
   * 0 on error (with a message), 1 otherwise.
   */
  int RenderImage(vtkVolumeProperty* property, vtkMatrix4x4* worldToView, vtkMatrix4x4* projection,
    int width, int height, vtkFloatArray* rgba, vtkFloatArray* depth,
    vtkFloatArray* opaqueDepth = nullptr);

  void ReleaseGraphicsResources(vtkWindow*) override;

protected:
  vtkBezierVolumeMapper();
  ~vtkBezierVolumeMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  int InterpolationMode = TRICUBIC;
  double Tension = 1.0;
  vtkTypeBool UseMonotoneLimiter = false;
  double StepScale = 1.0;
  int MaximumStepsPerAxis = 256;
  vtkTypeBool SkipTransparentCells = true;
  int OpacityMode = PHYSICAL;
  vtkTypeBool UseThicknessCorrection = false;
  double Gamma = 1.0;
  int SortMode = SORT_TOPOLOGICAL;
  int RenderMethod = FORWARD_DIFFERENCES;
  double ReferenceTolerance = 1e-4;
  int VectorMode = MAGNITUDE;
  int VectorComponent = 0;
  float ImageSampleDistance = 1.0f;
  float MinimumImageSampleDistance = 1.0f;
  float MaximumImageSampleDistance = 10.0f;
  vtkTypeBool AutoAdjustSampleDistances = true;
  int NumberOfThreads = 0;

  vtkIdType NumberOfCellsRendered = 0;
  vtkIdType NumberOfCellsCulled = 0;
  vtkIdType NumberOfCellsSkipped = 0;
  vtkIdType NumberOfCellsTransparent = 0;
  vtkIdType NumberOfSamples = 0;
  vtkIdType NumberOfSegmentsComposited = 0;
  vtkIdType NumberOfRedundantSamples = 0;
  vtkIdType NumberOfCellsInCycles = 0;
  vtkIdType NumberOfJoinedFaces = 0;
  double SetupTime = 0.0;
  double SortTime = 0.0;
  double CompositeTime = 0.0;
  double DisplayTime = 0.0;

  vtkRayCastImageDisplayHelper* ImageDisplayHelper = nullptr;
  vtkTimerLog* Timer = nullptr;
  double LastRenderTime = 0.0;

private:
  vtkBezierVolumeMapper(const vtkBezierVolumeMapper&) = delete;
  void operator=(const vtkBezierVolumeMapper&) = delete;

  class vtkInternals;
  std::unique_ptr<vtkInternals> Internals;

  // Builds or keeps the input cache; false (after an error message) when nothing can render.
  bool PrepareInput();
  // Renders into the internal frame set up by the caller; false on error or abort.
  bool RenderFrame(vtkVolumeProperty* property, vtkRenderWindow* abortWindow);
  // The internal frame for an image of width x height; false (after an error) when it cannot
  // be allocated.
  bool SetupFrame(int width, int height, vtkMatrix4x4* worldToView, vtkMatrix4x4* projection);
  // RenderFrame, with an allocation failure reported as an error and a cleared image.
  bool GuardedRenderFrame(vtkVolumeProperty* property, vtkRenderWindow* abortWindow);
};

#endif
