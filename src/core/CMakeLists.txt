# SPDX-License-Identifier: MIT
# luxplan::core — units and geometry helpers, the Scene, Progress, diagnostics, errors and
# checks. Depends on Eigen and fmt (and CGAL, privately, for polygon triangulation).
add_library(luxplan_core
  error.cpp
  geometry.cpp
  memory.cpp
  aside_file.cpp
  version.cpp
  progress.cpp
  scene.cpp
  setting.cpp
  text.cpp
  triangulate.cpp
)
add_library(luxplan::core ALIAS luxplan_core)
target_include_directories(luxplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The version reaches one source file only (luxplan/core/version.h): a bump rebuilds it alone,
# and nothing that links luxplan::core sees the macro.
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS LUXPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(luxplan_core
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL fmt::fmt luxplan::warnings)
set_target_properties(luxplan_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
