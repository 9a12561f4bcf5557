# SPDX-License-Identifier: MIT
# luxplan::report — compliance reports (PDF, CSV, JSON) from a plain-data report model.
# Qt stays here: its headers appear in no public header of this library.
find_package(Qt5 5.15 REQUIRED COMPONENTS Gui)

add_library(luxplan_report
  src/exports.cpp
  src/pdf_report.cpp
  src/plan_drawing.cpp
  src/contours.cpp
  src/page_writer.cpp
  src/headless.cpp
)
add_library(luxplan::report ALIAS luxplan_report)
target_include_directories(luxplan_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_report
  PUBLIC luxplan::core
  PRIVATE luxplan::photometry Qt5::Gui fmt::fmt luxplan::warnings)
set_target_properties(luxplan_report PROPERTIES EXPORT_NAME report POSITION_INDEPENDENT_CODE ON)
