# libFuzzer target: the filter and the window-free renderer on random small grids and cameras.
add_executable(bvFuzzRenderer bvFuzzRenderer.cxx)
target_compile_options(bvFuzzRenderer PRIVATE -fsanitize=fuzzer)
target_link_options(bvFuzzRenderer PRIVATE -fsanitize=fuzzer)
target_link_libraries(bvFuzzRenderer PRIVATE BezierVolume::Filters BezierVolume::Rendering
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingVolume
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS bvFuzzRenderer
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

# Every input that ever failed, and the seeds, replayed once (-runs=0): regression tests.
add_test(NAME BezierVolumeFuzz-Regressions
  COMMAND bvFuzzRenderer -runs=0 "${CMAKE_CURRENT_SOURCE_DIR}/regressions"
    "${CMAKE_CURRENT_SOURCE_DIR}/seeds")
