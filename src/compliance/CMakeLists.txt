# SPDX-License-Identifier: MIT
# luxplan::compliance — calculation grids, the EN 12464-1 table, statistics and verdicts (Em,
# U0, walls and ceiling, UGR_L, Ra, Ez). Depends on core and photometry.

# The EN 12464-1 requirements table is compiled in, so the binaries need no data path.
set(LUXPLAN_REQUIREMENTS_JSON "${PROJECT_SOURCE_DIR}/data/requirements/en12464-1.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${LUXPLAN_REQUIREMENTS_JSON}")
file(READ "${LUXPLAN_REQUIREMENTS_JSON}" LUXPLAN_REQUIREMENTS_TEXT)
configure_file(requirements_data.cpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/requirements_data.cpp" @ONLY)

add_library(luxplan_compliance
  grid.cpp
  requirements.cpp
  statistics.cpp
  surfaces.cpp
  glare.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/requirements_data.cpp"
)
add_library(luxplan::compliance ALIAS luxplan_compliance)
target_include_directories(luxplan_compliance PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_compliance
  PUBLIC luxplan::core luxplan::photometry
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json luxplan::warnings)
set_target_properties(luxplan_compliance PROPERTIES EXPORT_NAME compliance POSITION_INDEPENDENT_CODE ON)
