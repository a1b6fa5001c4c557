# Tests that cross modules: pvpython, Debian's python3, the plugin.
set(_bv_test_dir "${CMAKE_CURRENT_SOURCE_DIR}/Python")
set(_bv_baselines "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline")
set(_bv_temp "${CMAKE_BINARY_DIR}/Testing/Temporary")
set(_bv_env
  "PYTHONPATH=${_bv_test_dir}:${BEZIERVOLUME_PYTHONPATH}"
  "BEZIERVOLUME_DATA_DIR=${BEZIERVOLUME_DATA_DIR}"
  "BEZIERVOLUME_TEMP_DIR=${_bv_temp}")

find_program(BEZIERVOLUME_PVPYTHON pvpython)
find_program(BEZIERVOLUME_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(BEZIERVOLUME_PVBATCH pvbatch)
find_program(BEZIERVOLUME_PARAVIEW paraview)
find_program(BEZIERVOLUME_MPIEXEC NAMES mpirun mpiexec)
find_program(BEZIERVOLUME_XVFB_RUN xvfb-run)
# X connections failing now and then ("bad X server connection", or pvserver reporting that it
# cannot render) were Xvfb resetting itself when its last client disconnected: a process that
# opens a second connection just then (ParaView probes the rendering capabilities with a
# window, then opens its own) is refused. pvserver with two ranks lost a connection in 2 runs of
# 8 without -noreset, in none of 24 with it. The MPI tests get their own server (no access
# control, no reset); .ci/test runs ctest under one started with -noreset too. Any remaining
# failure of that kind is retried once, on that message only.
set(_bv_mpi_x)
if (BEZIERVOLUME_SYSTEM_PYTHON)
  set(_bv_mpi_x ${BEZIERVOLUME_SYSTEM_PYTHON} "${_bv_test_dir}/retry_on_x_failure.py")
endif ()
if (BEZIERVOLUME_XVFB_RUN)
  list(APPEND _bv_mpi_x ${BEZIERVOLUME_XVFB_RUN} -a -s "-ac -noreset -screen 0 1024x768x24")
endif ()

# Any test's process can meet the same failure when several X clients start at once (seen as
# a SIGABRT in vtkXOpenGLRenderWindow::CreateAWindow after "bad X server connection", mostly
# when two test suites share a machine): every test is retried once on that message only.
set(_bv_x_retry)
if (BEZIERVOLUME_SYSTEM_PYTHON)
  set(_bv_x_retry ${BEZIERVOLUME_SYSTEM_PYTHON} "${_bv_test_dir}/retry_on_x_failure.py")
endif ()

function (bezier_volume_test name)
  add_test(NAME ${name} COMMAND ${_bv_x_retry} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${_bv_env}"
    SKIP_RETURN_CODE 125
    TIMEOUT 600)
endfunction ()

if (BEZIERVOLUME_BUILD_PLUGIN AND BEZIERVOLUME_PVPYTHON)
  bezier_volume_test(BezierVolume-pvpython-PluginPython
    ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/TestPluginPython.py" "$<TARGET_FILE:BezierVolume>")
  bezier_volume_test(BezierVolume-pvpython-FilterSurfaceBluntFin
    ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/TestFilterSurfaceBluntFin.py"
    "$<TARGET_FILE:BezierVolume>" "${_bv_baselines}/FilterSurfaceBluntFin.png"
    "${_bv_temp}/FilterSurfaceBluntFin.png")
  # The Bezier Volume representation: PLOT3D straight in, and through the filter's Bezier cells
  # (one baseline: both render the same image), pvbatch, MPI against the serial baseline, the
  # GUI, and state files.
  set(_bv_rep "${_bv_test_dir}/TestBezierVolumeRepresentation.py")
  bezier_volume_test(BezierVolume-pvpython-RepresentationBluntFin
    ${BEZIERVOLUME_PVPYTHON} "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" bluntfin
    "${_bv_baselines}/BezierVolumeRepresentationBluntFin.png" "${_bv_temp}/RepresentationBluntFin.png")
  bezier_volume_test(BezierVolume-pvpython-RepresentationBluntFinCells
    ${BEZIERVOLUME_PVPYTHON} "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" bluntfin-cells
    "${_bv_baselines}/BezierVolumeRepresentationBluntFin.png" "${_bv_temp}/RepresentationBluntFinCells.png")
  # A multiblock of two structured blocks of the warped grid renders as the whole grid.
  bezier_volume_test(BezierVolume-pvpython-RepresentationWarpedBlocks
    ${BEZIERVOLUME_PVPYTHON} "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" warped-blocks
    "${_bv_baselines}/BezierVolumeRepresentationWarped.png" "${_bv_temp}/RepresentationWarpedBlocks.png")
  bezier_volume_test(BezierVolume-pvpython-RepresentationEditors
    ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/TestBezierVolumeEditors.py" "$<TARGET_FILE:BezierVolume>")
  bezier_volume_test(BezierVolume-pvpython-RepresentationState
    ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/TestBezierVolumeState.py" "$<TARGET_FILE:BezierVolume>"
    "${_bv_temp}/BezierVolumeState.pvsm")
  if (BEZIERVOLUME_PVBATCH)
    bezier_volume_test(BezierVolume-pvbatch-RepresentationBluntFin
      ${BEZIERVOLUME_PVBATCH} "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" bluntfin
      "${_bv_baselines}/BezierVolumeRepresentationBluntFin.png" "${_bv_temp}/pvbatchRepresentationBluntFin.png")
    bezier_volume_test(BezierVolume-pvbatch-RepresentationWarped
      ${BEZIERVOLUME_PVBATCH} "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" warped
      "${_bv_baselines}/BezierVolumeRepresentationWarped.png" "${_bv_temp}/pvbatchRepresentationWarped.png")
    if (BEZIERVOLUME_MPIEXEC)
      # Two ranks, each rendering its piece of the warped grid with a ghost layer, composited
      # by ParaView: compared with the serial baseline.
      bezier_volume_test(BezierVolume-mpi-RepresentationWarped
        ${_bv_mpi_x} ${BEZIERVOLUME_MPIEXEC} --allow-run-as-root -np 2 ${BEZIERVOLUME_PVBATCH} --symmetric
        "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" warped
        "${_bv_baselines}/BezierVolumeRepresentationWarped.png" "${_bv_temp}/mpiRepresentationWarped.png")
      # The warped grid written as a .pvts (a piece per rank) and read back by ParaView's reader,
      # which splits it by extents and brings each piece its ghost layer.
      bezier_volume_test(BezierVolume-mpi-RepresentationWarpedPvts
        ${_bv_mpi_x} ${BEZIERVOLUME_MPIEXEC} --allow-run-as-root -np 2 ${BEZIERVOLUME_PVBATCH} --symmetric
        "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" warped-pvts
        "${_bv_baselines}/BezierVolumeRepresentationWarped.png" "${_bv_temp}/mpiRepresentationWarpedPvts.png")
      # Two structured blocks split across the ranks (each rank holds part of both), and the
      # filter's Bezier cells redistributed by ParaView's Redistribute DataSet (kd-tree regions,
      # each boundary cell assigned to one region): against the same serial baseline.
      bezier_volume_test(BezierVolume-mpi-RepresentationWarpedBlocks
        ${_bv_mpi_x} ${BEZIERVOLUME_MPIEXEC} --allow-run-as-root -np 2 ${BEZIERVOLUME_PVBATCH} --symmetric
        "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" warped-blocks
        "${_bv_baselines}/BezierVolumeRepresentationWarped.png" "${_bv_temp}/mpiRepresentationWarpedBlocks.png")
      bezier_volume_test(BezierVolume-mpi-RepresentationWarpedRedistributed
        ${_bv_mpi_x} ${BEZIERVOLUME_MPIEXEC} --allow-run-as-root -np 2 ${BEZIERVOLUME_PVBATCH} --symmetric
        "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" warped-d3
        "${_bv_baselines}/BezierVolumeRepresentationWarped.png" "${_bv_temp}/mpiRepresentationWarpedD3.png")
      # `mpirun -np 2 pvserver` with a pvpython client; each server rank on an Xvfb of its own.
      bezier_volume_test(BezierVolume-pvserver-RepresentationWarped
        ${_bv_mpi_x} ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/TestPvserver.py"
        "$<TARGET_FILE:BezierVolume>" "${_bv_baselines}/BezierVolumeRepresentationWarped.png"
        "${_bv_temp}/pvserverRepresentationWarped.png")
      # Plain (non-symmetric) pvbatch on the blunt fin, a single block that the PLOT3D reader
      # gives to rank 0 only: rank 1 renders an empty piece. It hung once in ~25 runs before
      # the representation kept its pieces stable between updates (rank 0 in the view's
      # ordered-compositing AllGather, rank 1 back in its RMI loop), not in 45 runs since; a
      # hang would fail here within the timeout.
      bezier_volume_test(BezierVolume-mpi-RepresentationBluntFinEmptyRank
        ${_bv_mpi_x} ${BEZIERVOLUME_MPIEXEC} --allow-run-as-root -np 2 ${BEZIERVOLUME_PVBATCH}
        "${_bv_rep}" "$<TARGET_FILE:BezierVolume>" bluntfin
        "${_bv_baselines}/BezierVolumeRepresentationBluntFin.png" "${_bv_temp}/mpiRepresentationBluntFin.png")
      set_tests_properties(BezierVolume-mpi-RepresentationBluntFinEmptyRank PROPERTIES TIMEOUT 180)
    endif ()
  endif ()
  if (BEZIERVOLUME_PARAVIEW)
    bezier_volume_test(BezierVolume-gui-Representation
      ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/RunGuiTest.py" ${BEZIERVOLUME_PARAVIEW}
      "$<TARGET_FILE_DIR:BezierVolume>" "${_bv_baselines}/BezierVolumeRepresentationGui.png"
      "${_bv_temp}/RepresentationGui.png")
  endif ()
  # The README's main command, run as written (built-in dataset, no ../shared needed).
  bezier_volume_test(BezierVolume-pvpython-MainJob
    ${BEZIERVOLUME_PVPYTHON} "${PROJECT_SOURCE_DIR}/Examples/render_builtin.py"
    --plugin "$<TARGET_FILE:BezierVolume>" --output "${_bv_temp}/main_job.png")
endif ()

# The benchmark script (Testing/Benchmark) end to end, shrunk to a small built-in grid.
if (BEZIERVOLUME_WRAP_PYTHON AND BEZIERVOLUME_PVPYTHON)
  bezier_volume_test(BezierVolume-pvpython-Benchmark
    ${BEZIERVOLUME_PVPYTHON} "${_bv_test_dir}/TestBenchmark.py")
endif ()

# The profiling harness of Documentation/benchmark/profile-log.md (window-free frames of the
# benchmark's scenes, for callgrind, perf and old-against-new timing), checked to render a
# built-in grid and a PLOT3D dataset (skipped where ../shared/data is absent).
add_executable(BezierVolumeProfile Benchmark/bvProfile.cxx)
target_link_libraries(BezierVolumeProfile PRIVATE BezierVolume::Filters BezierVolume::Rendering
  VTK::CommonCore VTK::CommonDataModel VTK::IOParallel VTK::RenderingCore VTK::RenderingVolume)
target_compile_definitions(BezierVolumeProfile PRIVATE
  "BEZIERVOLUME_DATA_DIR=\"${BEZIERVOLUME_DATA_DIR}\"")
# The mapper tests' scene helpers (the paper's hue ramp property).
target_include_directories(BezierVolumeProfile PRIVATE
  "${PROJECT_SOURCE_DIR}/Rendering/Testing/Cxx")
bezier_volume_test(BezierVolume-Profile-Warped
  "$<TARGET_FILE:BezierVolumeProfile>" --scene warped8 --frames 2 --threads 2 --size 64 --check)
bezier_volume_test(BezierVolume-Profile-BluntFin
  "$<TARGET_FILE:BezierVolumeProfile>" --scene bluntfin --frames 2 --size 128 --check)

if (BEZIERVOLUME_WRAP_PYTHON AND BEZIERVOLUME_SYSTEM_PYTHON)
  bezier_volume_test(BezierVolume-python3-Import
    ${BEZIERVOLUME_SYSTEM_PYTHON} -c
    "from bezier_volume import vtkStructuredGridToBezierHexahedra, vtkBezierVolumeSource, vtkBezierVolumeMapper; s = vtkBezierVolumeSource(); f = vtkStructuredGridToBezierHexahedra(); f.SetInputConnection(s.GetOutputPort()); f.Update(); assert f.GetOutput().GetNumberOfCells() == 3; m = vtkBezierVolumeMapper(); m.SetOpacityModeToPerLayer(); assert m.GetOpacityMode() == m.PER_LAYER; m.SetStepScale(100); assert m.GetStepScale() == 8.0; print('ok')")
endif ()
