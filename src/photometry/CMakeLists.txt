# SPDX-License-Identifier: MIT
# luxplan::photometry — IES LM-63 and EULUMDAT readers, the Photometry type, summaries, what a
# placed luminaire emits, UGR tables (CIE 190). Depends on core.

# The luminaire a design places when it is given none is compiled in, so the binaries need no
# data path.
set(LUXPLAN_DEFAULT_LUMINAIRE "${PROJECT_SOURCE_DIR}/data/photometry/examp1.ies")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${LUXPLAN_DEFAULT_LUMINAIRE}")
file(READ "${LUXPLAN_DEFAULT_LUMINAIRE}" LUXPLAN_DEFAULT_LUMINAIRE_TEXT)
configure_file(default_luminaire.cpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/default_luminaire.cpp" @ONLY)

add_library(luxplan_photometry
  photometry.cpp
  ies_reader.cpp
  eulumdat_reader.cpp
  summary.cpp
  formats.cpp
  luminous_area.cpp
  luminaire.cpp
  ugr.cpp
  colour_rendering.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/default_luminaire.cpp"
)
add_library(luxplan::photometry ALIAS luxplan_photometry)
target_include_directories(luxplan_photometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_photometry
  PUBLIC luxplan::core
  PRIVATE fmt::fmt luxplan::warnings)
set_target_properties(luxplan_photometry PROPERTIES EXPORT_NAME photometry POSITION_INDEPENDENT_CODE ON)
