cmake_minimum_required(VERSION 3.16)
# C must be enabled too: Debian's VTK (pulled in by PCL) probes MPI with a C compiler.
project(pcl_decoration VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PCL_DECORATION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PCL_DECORATION_BUILD_EXAMPLES "Build the example programs" ON)
option(PCL_DECORATION_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(PCL_DECORATION_BUILD_PYTHON "Build the Python module pcl_decoration (pybind11; python/)" ON)
option(PCL_DECORATION_FUZZ "Build the libFuzzer target fuzz/segment_fuzzer (clang only; scripts/fuzz.sh)" OFF)
option(PCL_DECORATION_RUN_POINT_TYPES_ONLY
       "Instantiate the stages for the point types the tests and tools run only (PointXYZ, PointXYZL): the sanitizer build's, faster to compile; a library to install needs all five"
       OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(PCL 1.13 REQUIRED COMPONENTS
  common io search kdtree octree filters features segmentation surface sample_consensus visualization)
find_package(OpenMP)

# ---------------------------------------------------------------------------------------------
# Core library: every pipeline stage. Each template stage has its body in
# include/pcl_decoration/impl/*.hpp and is instantiated once, for the common point types, in
# src/<stage>.cpp (their private parts in src/detail/). It links no PCL module that pulls in VTK
# (pcl_io and pcl_surface do).
# Data library (pcl_decoration_io): reading clouds and meshes (io.h), the synthetic limbs and the
# grafts with their ground truth (synthetic_limb.h, limb_graft.h) and scoring (evaluation.h).
set(PCL_DECORATION_IO_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/evaluation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/file_headers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/limb_decoration_shapes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/limb_graft.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_formats.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_labels.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/synthetic_limb.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/synthetic_limb_surface.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/text_cloud.cpp)
file(GLOB PCL_DECORATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/*.cpp)
list(REMOVE_ITEM PCL_DECORATION_SOURCES ${PCL_DECORATION_IO_SOURCES})
add_library(pcl_decoration SHARED ${PCL_DECORATION_SOURCES})
add_library(pcl_decoration::pcl_decoration ALIAS pcl_decoration)
target_include_directories(pcl_decoration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_decoration PUBLIC
  pcl_common pcl_search pcl_kdtree pcl_octree pcl_filters pcl_features pcl_segmentation
  pcl_sample_consensus
  # Debian's FLANN headers (included by PCL's kd-tree) call LZ4 inline: any program that
  # instantiates a pcl::Feature or a KdTreeFLANN itself needs liblz4 at link time.
  lz4)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_decoration PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_options(pcl_decoration PRIVATE -Wall -Wextra)
if(PCL_DECORATION_RUN_POINT_TYPES_ONLY)
  target_compile_definitions(pcl_decoration PRIVATE PCL_DECORATION_INSTANTIATE_RUN_TYPES_ONLY)
endif()
set_target_properties(pcl_decoration PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0 EXPORT_NAME pcl_decoration)

add_library(pcl_decoration_io SHARED ${PCL_DECORATION_IO_SOURCES})
add_library(pcl_decoration::pcl_decoration_io ALIAS pcl_decoration_io)
target_link_libraries(pcl_decoration_io PUBLIC pcl_decoration pcl_io)
target_compile_options(pcl_decoration_io PRIVATE -Wall -Wextra)
set_target_properties(pcl_decoration_io PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0 EXPORT_NAME pcl_decoration_io)

# Installed programs and libraries find the libraries beside them (bin/ -> the library folder).
file(RELATIVE_PATH PCL_DECORATION_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${PCL_DECORATION_BIN_TO_LIB}")
set_target_properties(pcl_decoration pcl_decoration_io PROPERTIES INSTALL_RPATH "$ORIGIN")

# Pictures (labelled-cloud renders, curve plots): a separate library, so that users of the
# segmentation do not need VTK's rendering at run time.
file(GLOB PCL_DECORATION_VIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/visualization/*.cpp)
add_library(pcl_decoration_visualization SHARED ${PCL_DECORATION_VIS_SOURCES})
add_library(pcl_decoration::pcl_decoration_visualization ALIAS pcl_decoration_visualization)
target_link_libraries(pcl_decoration_visualization PUBLIC pcl_decoration pcl_visualization)
target_compile_options(pcl_decoration_visualization PRIVATE -Wall -Wextra)
set_target_properties(pcl_decoration_visualization PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  EXPORT_NAME pcl_decoration_visualization INSTALL_RPATH "$ORIGIN")

# ---------------------------------------------------------------------------------------------
# Example programs: one per stage, each examples/<name>.cpp becomes pcl_decoration_<name>.
if(PCL_DECORATION_BUILD_EXAMPLES)
  file(GLOB PCL_DECORATION_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
  foreach(example_source ${PCL_DECORATION_EXAMPLES})
    get_filename_component(example_name ${example_source} NAME_WE)
    add_executable(pcl_decoration_${example_name} ${example_source})
    target_link_libraries(pcl_decoration_${example_name} PRIVATE pcl_decoration pcl_decoration_io
      pcl_decoration_visualization)
    install(TARGETS pcl_decoration_${example_name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
endif()

# Not with the fuzzer's instrumented library: an ASan-built extension needs the ASan runtime
# preloaded into the interpreter.
if(PCL_DECORATION_BUILD_PYTHON AND NOT PCL_DECORATION_FUZZ)
  add_subdirectory(python)
endif()

if(PCL_DECORATION_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()

# API reference from the public headers' comments (docs/Doxyfile.in, Debian's doxygen):
# `cmake --build build --target doc` writes build/doc/html/; the test Doxygen fails on any warning.
configure_file(docs/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/doc)
add_custom_target(doc COMMAND doxygen ${PROJECT_BINARY_DIR}/Doxyfile WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "API reference in ${PROJECT_BINARY_DIR}/doc/html")

if(PCL_DECORATION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
  add_test(NAME Doxygen COMMAND doxygen ${PROJECT_BINARY_DIR}/Doxyfile WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Doxygen PROPERTIES LABELS "docs" TIMEOUT 300)
endif()

if(PCL_DECORATION_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------------------------------------
# Installation and the exported CMake package: find_package(pcl_decoration) in outside projects.
install(TARGETS pcl_decoration pcl_decoration_io pcl_decoration_visualization EXPORT pcl_decorationTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/pcl_decoration DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pcl_decorationTargets NAMESPACE pcl_decoration::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_decoration)
configure_package_config_file(cmake/pcl_decorationConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_decorationConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_decoration)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_decorationConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_decorationConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_decorationConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_decoration)
install(FILES package.xml LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_decoration)
