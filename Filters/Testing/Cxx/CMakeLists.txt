vtk_add_test_cxx(vtkBezierVolumeFiltersCxxTests tests
  NO_VALID
  TestBezierVolumeSource.cxx
  TestStructuredGridToBezierHexahedra.cxx)
vtk_test_cxx_executable(vtkBezierVolumeFiltersCxxTests tests)
target_link_libraries(vtkBezierVolumeFiltersCxxTests PRIVATE BezierVolume::Core)
target_compile_definitions(vtkBezierVolumeFiltersCxxTests PRIVATE
  "BEZIERVOLUME_DATA_DIR=\"${BEZIERVOLUME_DATA_DIR}\"")
