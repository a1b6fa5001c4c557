paraview_add_plugin(BezierVolume
  VERSION "${PROJECT_VERSION}"
  MODULES BezierVolume::Filters BezierVolume::Rendering BezierVolume::Representations
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${PROJECT_SOURCE_DIR}/Rendering/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representations/vtk.module"

  MODULE_ARGS ${_bezier_volume_test_args}
  SERVER_MANAGER_XML BezierVolume.xml BezierVolumeRepresentation.xml
  XML_DOCUMENTATION OFF)
