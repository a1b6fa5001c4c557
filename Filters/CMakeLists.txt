set(classes
  vtkBezierVolumeSource
  vtkStructuredGridToBezierHexahedra)

# Internal helpers shared with the Rendering module; not wrapped.
set(nowrap_classes
  vtkBezierVolumeGridNodes)
set(nowrap_headers
  vtkBezierVolumeThreads.h)

vtk_module_add_module(BezierVolume::Filters
  CLASSES ${classes}
  NOWRAP_CLASSES ${nowrap_classes}
  NOWRAP_HEADERS ${nowrap_headers})
vtk_module_link(BezierVolume::Filters PRIVATE BezierVolume::Core)
