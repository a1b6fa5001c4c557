# Tests of the VTK-free math core: plain executables, exact properties.
foreach (test IN ITEMS TestCatmullRom TestBernstein TestForwardDifference TestOpacity
    TestCellRenderer TestVisibility TestReferenceIntegrator)
  add_executable(BezierVolumeCore-${test} ${test}.cxx)
  target_link_libraries(BezierVolumeCore-${test} PRIVATE BezierVolume::Core)
  add_test(NAME BezierVolumeCore-${test} COMMAND BezierVolumeCore-${test})
endforeach ()
