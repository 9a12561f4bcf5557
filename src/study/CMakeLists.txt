# SPDX-License-Identifier: MIT
# luxplan::study — a study of one building: open, analyze, design, edit and save. The CLI and the
# GUI both call this layer, so the numbers they show are the same. It sits above core, transport,
# optimize and report (which may not depend on one another upwards), so it is a library of its own.
add_library(luxplan_study
  src/analysis.cpp
  src/operator_study.cpp
  src/design.cpp
  src/glare_estimate.cpp
  src/report_builder.cpp
  src/project_writer.cpp
  src/study.cpp
  src/room_selection.cpp
)
add_library(luxplan::study ALIAS luxplan_study)
target_include_directories(luxplan_study PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_study
  PUBLIC luxplan::core luxplan::photometry luxplan::compliance luxplan::io luxplan::transport luxplan::optimize luxplan::report
  PRIVATE fmt::fmt TBB::tbb luxplan::warnings)
set_target_properties(luxplan_study PROPERTIES EXPORT_NAME study POSITION_INDEPENDENT_CODE ON)
