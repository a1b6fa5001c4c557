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

function (bezier_volume_test name)
  add_test(NAME ${name} COMMAND ${ARGN})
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
  # The README's main command, run as written (built-in dataset, no ../shared needed).
  bezier_volume_test(BezierVolume-pvpython-MainJob
    ${BEZIERVOLUME_PVPYTHON} "${PROJECT_SOURCE_DIR}/Examples/render_builtin.py"
    --plugin "$<TARGET_FILE:BezierVolume>" --output "${_bv_temp}/main_job.png")
endif ()

if (BEZIERVOLUME_WRAP_PYTHON AND BEZIERVOLUME_SYSTEM_PYTHON)
  bezier_volume_test(BezierVolume-python3-Import
    ${BEZIERVOLUME_SYSTEM_PYTHON} -c
    "from bezier_volume import vtkStructuredGridToBezierHexahedra, vtkBezierVolumeSource, vtkBezierVolumeMapper; s = vtkBezierVolumeSource(); f = vtkStructuredGridToBezierHexahedra(); f.SetInputConnection(s.GetOutputPort()); f.Update(); assert f.GetOutput().GetNumberOfCells() == 3; m = vtkBezierVolumeMapper(); m.SetOpacityModeToPerLayer(); assert m.GetOpacityMode() == m.PER_LAYER; m.SetStepScale(100); assert m.GetStepScale() == 8.0; print('ok')")
endif ()
