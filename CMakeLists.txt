cmake_minimum_required(VERSION 3.16)
project(BezierVolume VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(BEZIERVOLUME_BUILD_PLUGIN
  "Build the ParaView plugin (OFF: only the two VTK modules, against ParaView's bundled VTK)" ON)
option(BEZIERVOLUME_WRAP_PYTHON "Wrap the VTK modules for Python (package bezier_volume)" ON)
option(BUILD_TESTING "Build the tests" ON)
# Shared modules: the plugin and the Python package then use one copy of every class.
option(BUILD_SHARED_LIBS "Build the VTK modules as shared libraries" ON)

# Sanitizers: everything of this project (not ParaView's libraries) built with AddressSanitizer
# and UndefinedBehaviorSanitizer, any finding fatal. Meant for the C++ tests (see .ci/test);
# Python cannot load ASan libraries without LD_PRELOAD, so configure with
# -DBEZIERVOLUME_BUILD_PLUGIN=OFF -DBEZIERVOLUME_WRAP_PYTHON=OFF.
option(BEZIERVOLUME_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if (BEZIERVOLUME_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif ()
# libFuzzer targets (Testing/Fuzz; clang only). All of the project's code then carries the
# coverage instrumentation that guides the fuzzer.
option(BEZIERVOLUME_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if (BEZIERVOLUME_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif ()

# No contraction of a * b + c into fused multiply-adds: the renderer relies on the same bits
# from different code paths (the Catmull-Rom fast and general paths, a face tessellated by
# both of its cells, a strip's vertices and the lattice's), and a compiler may fuse in one path
# and not another once the target has FMA (-march=native, x86-64-v3; GCC's default is to fuse
# across statements). Without FMA in the target, as in the default x86-64 build, this changes
# nothing.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)

# Where the real CFD datasets live (tests skip cleanly when the folder is absent).
set(BEZIERVOLUME_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
  CACHE PATH "Folder holding the PLOT3D datasets (bluntfinxyz.bin, ...)")

# The VTK-free math core: header-only C++17 + GLM.
find_path(BEZIERVOLUME_GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
add_library(BezierVolumeCore INTERFACE)
add_library(BezierVolume::Core ALIAS BezierVolumeCore)
target_include_directories(BezierVolumeCore INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core>"
  "$<BUILD_INTERFACE:${BEZIERVOLUME_GLM_INCLUDE_DIR}>")
target_compile_features(BezierVolumeCore INTERFACE cxx_std_17)

if (BUILD_TESTING)
  include(CTest)
  enable_testing()
  add_subdirectory(Core/Testing)
endif ()

set(_bezier_volume_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonSystem CommonTransforms
  FiltersCore FiltersGeneral FiltersGeometry FiltersSources FiltersExtraction
  RenderingCore RenderingVolume RenderingVolumeOpenGL2 RenderingOpenGL2 InteractionStyle
  IOParallel IOImage IOXML ParallelCore TestingCore TestingRendering)

if (BEZIERVOLUME_BUILD_PLUGIN)
  find_package(ParaView REQUIRED COMPONENTS RemotingViews RemotingServerManager VTKExtensionsCore)
  if (BEZIERVOLUME_WRAP_PYTHON AND NOT PARAVIEW_USE_PYTHON)
    message(STATUS "ParaView was built without Python: not wrapping bezier_volume.")
    set(BEZIERVOLUME_WRAP_PYTHON OFF)
  endif ()
else ()
  # ParaView's bundled VTK (found through ParaView's own config folder) links Python: use the
  # system interpreter it was built with, not a pyenv one on PATH.
  if (NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif ()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  find_package(ParaView QUIET COMPONENTS VTKExtensionsCore)
  if (ParaView_FOUND AND NOT VTK_DIR)
    set(VTK_DIR "${ParaView_DIR}/vtk")
  endif ()
  find_package(VTK REQUIRED COMPONENTS ${_bezier_volume_vtk_components})
endif ()

if (BUILD_TESTING)
  include(ExternalData)
  set(ExternalData_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
  set(ExternalData_BINARY_ROOT "${CMAKE_CURRENT_BINARY_DIR}/ExternalData")
  # Baselines are plain files in the source tree; nothing is ever downloaded.
  set(ExternalData_URL_TEMPLATES "file://${CMAKE_CURRENT_SOURCE_DIR}/Testing/Data/%(algo)/%(hash)")
  set(_bezier_volume_test_args
    TEST_DATA_TARGET BezierVolumeData
    TEST_INPUT_DATA_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/Testing/Data"
    TEST_OUTPUT_DATA_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/ExternalData/Testing"
    TEST_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/Testing/Temporary")
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/Testing/Temporary")
endif ()

set(_bezier_volume_module_files
  "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module")

if (BEZIERVOLUME_BUILD_PLUGIN)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS _bezier_volume_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS ${_bezier_volume_plugins}
    AUTOLOAD ${_bezier_volume_plugins}
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
    PLUGINS_FILE_NAME "bezier_volume.plugins.xml"
    TARGET BezierVolumePlugins)
else ()
  vtk_module_scan(
    MODULE_FILES ${_bezier_volume_module_files}
    REQUEST_MODULES BezierVolume::Filters BezierVolume::Rendering
    PROVIDES_MODULES _bezier_volume_modules
    ENABLE_TESTS DEFAULT)
  vtk_module_build(
    MODULES ${_bezier_volume_modules}
    INSTALL_EXPORT BezierVolume
    ${_bezier_volume_test_args})
endif ()

if (BEZIERVOLUME_WRAP_PYTHON)
  vtk_module_python_default_destination(_bezier_volume_python_destination)
  vtk_module_wrap_python(
    MODULES BezierVolume::Filters BezierVolume::Rendering
    TARGET BezierVolume::Python
    PYTHON_PACKAGE bezier_volume
    MODULE_DESTINATION "${_bezier_volume_python_destination}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/BezierVolume"
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF
    INSTALL_EXPORT BezierVolumePython)
  # The package's __init__ gathers every wrapped class of both modules.
  configure_file(Python/bezier_volume/__init__.py
    "${CMAKE_BINARY_DIR}/${_bezier_volume_python_destination}/bezier_volume/__init__.py" COPYONLY)
  install(FILES Python/bezier_volume/__init__.py
    DESTINATION "${_bezier_volume_python_destination}/bezier_volume")
  set(BEZIERVOLUME_PYTHONPATH "${CMAKE_BINARY_DIR}/${_bezier_volume_python_destination}")
endif ()

if (BUILD_TESTING)
  ExternalData_Add_Target(BezierVolumeData)
  add_subdirectory(Testing)
  if (BEZIERVOLUME_BUILD_FUZZERS)
    if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "BEZIERVOLUME_BUILD_FUZZERS needs clang (libFuzzer): "
        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
    endif ()
    add_subdirectory(Testing/Fuzz)
  endif ()
endif ()
