# SPDX-License-Identifier: MIT
# luxplan::core — scene model, importers, photometry, compliance. No Qt, VTK or Embree here.

# The EN 12464-1 requirements table is compiled in, so the binaries need no data path.
set(LUXPLAN_REQUIREMENTS_JSON "${PROJECT_SOURCE_DIR}/data/requirements/en12464-1.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${LUXPLAN_REQUIREMENTS_JSON}")
file(READ "${LUXPLAN_REQUIREMENTS_JSON}" LUXPLAN_REQUIREMENTS_TEXT)
configure_file(compliance/requirements_data.cpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/requirements_data.cpp" @ONLY)
# So is the luminaire a design places when it is given none.
set(LUXPLAN_DEFAULT_LUMINAIRE "${PROJECT_SOURCE_DIR}/data/photometry/examp1.ies")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${LUXPLAN_DEFAULT_LUMINAIRE}")
file(READ "${LUXPLAN_DEFAULT_LUMINAIRE}" LUXPLAN_DEFAULT_LUMINAIRE_TEXT)
configure_file(photometry/default_luminaire.cpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/default_luminaire.cpp" @ONLY)

add_library(luxplan_core
  core/error.cpp
  core/geometry.cpp
  core/memory.cpp
  core/aside_file.cpp
  core/version.cpp
  core/progress.cpp
  core/scene.cpp
  core/text.cpp
  core/triangulate.cpp
  io/atomic_file.cpp
  io/json_file.cpp
  io/obj_reader.cpp
  io/plan_reader.cpp
  io/plan_geometry.cpp
  io/ifc/step.cpp
  io/ifc/ifc_model.cpp
  io/ifc/ifc_geometry.cpp
  io/ifc/mesh_boolean.cpp
  io/ifc/room_type.cpp
  io/ifc/footprint.cpp
  io/ifc/wall_boundary.cpp
  io/ifc/ifc_reader.cpp
  io/ifc/ifc_writer.cpp
  io/ifc/ifc_scene_writer.cpp
  io/luminaire_file.cpp
  io/project.cpp
  io/room_observers.cpp
  photometry/photometry.cpp
  photometry/ies_reader.cpp
  photometry/eulumdat_reader.cpp
  photometry/summary.cpp
  photometry/luminous_area.cpp
  photometry/ugr.cpp
  photometry/colour_rendering.cpp
  compliance/grid.cpp
  compliance/requirements.cpp
  compliance/statistics.cpp
  compliance/surfaces.cpp
  compliance/glare.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/requirements_data.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/default_luminaire.cpp"
)
add_library(luxplan::core ALIAS luxplan_core)
target_include_directories(luxplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The version reaches one source file only (luxplan/core/version.h): a bump rebuilds it alone,
# and nothing that links luxplan::core sees the macro.
set_source_files_properties(core/version.cpp PROPERTIES COMPILE_DEFINITIONS LUXPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(luxplan_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL fmt::fmt spdlog::spdlog luxplan::warnings)
set_target_properties(luxplan_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
