set(classes
  vtkBezierVolumeMapper)

vtk_module_add_module(BezierVolume::Rendering
  CLASSES ${classes})
vtk_module_link(BezierVolume::Rendering PRIVATE BezierVolume::Core)
