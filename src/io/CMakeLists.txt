# SPDX-License-Identifier: MIT
# luxplan::io — importers (OBJ, floor-plan JSON, project, IFC) and writers (OBJ + MTL, IFC export of
# layouts, project), atomic output files, JSON files with located errors. Depends on core,
# photometry, compliance, CGAL and nlohmann-json.
add_library(luxplan_io
  atomic_file.cpp
  json_file.cpp
  obj_reader.cpp
  obj_writer.cpp
  plan_reader.cpp
  plan_geometry.cpp
  ifc/step.cpp
  ifc/ifc_model.cpp
  ifc/ifc_geometry.cpp
  ifc/mesh_boolean.cpp
  ifc/room_type.cpp
  ifc/footprint.cpp
  ifc/wall_boundary.cpp
  ifc/ifc_reader.cpp
  ifc/ifc_writer.cpp
  ifc/ifc_scene_writer.cpp
  luminaire_file.cpp
  project.cpp
  room_observers.cpp
)
add_library(luxplan::io ALIAS luxplan_io)
target_include_directories(luxplan_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_io
  PUBLIC luxplan::core luxplan::photometry luxplan::compliance nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL fmt::fmt luxplan::warnings)
set_target_properties(luxplan_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
