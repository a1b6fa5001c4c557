# Regression images (baselines in ../Data/Baseline) and window-free numbers.
vtk_add_test_cxx(vtkBezierVolumeRenderingCxxTests tests
  TestBezierVolumeMapperSphere.cxx
  TestBezierVolumeMapperModes.cxx
  TestBezierVolumeMapperBluntFin.cxx
  TestBezierVolumeMapperNumbers.cxx,NO_VALID
  TestBezierVolumeMapperAccuracy.cxx,NO_VALID
  TestBezierVolumeMapperRobustness.cxx,NO_VALID
  TestBezierVolumeMapperMultiBlock.cxx,NO_VALID)
vtk_test_cxx_executable(vtkBezierVolumeRenderingCxxTests tests)
target_compile_definitions(vtkBezierVolumeRenderingCxxTests PRIVATE
  "BEZIERVOLUME_DATA_DIR=\"${BEZIERVOLUME_DATA_DIR}\"")
set_tests_properties(BezierVolume::RenderingCxx-TestBezierVolumeMapperBluntFin
  PROPERTIES SKIP_RETURN_CODE 125)
if (BEZIERVOLUME_SANITIZE)
  target_compile_definitions(vtkBezierVolumeRenderingCxxTests PRIVATE BEZIERVOLUME_SANITIZE)
endif ()
