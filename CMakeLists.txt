# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
# VTK's MPI module needs the C language enabled (see DESIGN.md), so enable it from the start.
project(luxplan VERSION 0.1.0 DESCRIPTION "Lighting analysis and inverse lighting design" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LUXPLAN_BUILD_TESTS "Build the GoogleTest binaries" ON)
option(LUXPLAN_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(LUXPLAN_USE_CCACHE "Use ccache when it is installed" ON)
option(LUXPLAN_FUZZ "Build the libFuzzer binaries of tests/fuzz (clang; see tools/fuzz.sh)" OFF)

if(LUXPLAN_USE_CCACHE)
  find_program(LUXPLAN_CCACHE ccache)
  if(LUXPLAN_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${LUXPLAN_CCACHE}")
    set(CMAKE_C_COMPILER_LAUNCHER "${LUXPLAN_CCACHE}")
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(LuxplanWarnings)
if(LUXPLAN_FUZZ)
  include(LuxplanFuzz)  # before any library, so that all of them are instrumented
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)  # CGAL ships a FindOpenMesh module that fails here
find_package(NLopt REQUIRED CONFIG)
# FLANN: its C++ API is header-only templates; its LZ4 serialisation needs liblz4, which its
# pkg-config file would pull in with HDF5 and MPI. Headers and lz4 are all luxplan uses.
find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
add_library(luxplan_flann INTERFACE)
target_include_directories(luxplan_flann SYSTEM INTERFACE ${FLANN_INCLUDE_DIR})
target_link_libraries(luxplan_flann INTERFACE ${LZ4_LIBRARY})

add_subdirectory(src)
add_subdirectory(src/report)
add_subdirectory(transport)
add_subdirectory(optimize)
add_subdirectory(src/study)
add_subdirectory(src/cli)
option(LUXPLAN_BUILD_GUI "Build luxplan-gui (Qt5 Widgets + VTK 9)" ON)
if(LUXPLAN_BUILD_GUI)
  add_subdirectory(gui)
endif()

if(LUXPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)  # tests/fuzz among them
elseif(LUXPLAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(LUXPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Install and export so another CMake project can find_package(luxplan).
include(CMakePackageConfigHelpers)
install(TARGETS luxplan_warnings luxplan_core luxplan_photometry luxplan_compliance luxplan_io luxplan_report luxplan_transport luxplan_optimize luxplan_study EXPORT luxplanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/core/include/luxplan src/photometry/include/luxplan src/compliance/include/luxplan
                  src/io/include/luxplan src/report/include/luxplan transport/include/luxplan optimize/include/luxplan src/study/include/luxplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT luxplanTargets NAMESPACE luxplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/luxplan)
configure_package_config_file(cmake/luxplanConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/luxplanConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/luxplan)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/luxplanConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/luxplanConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/luxplanConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/luxplan)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/luxplan)
