# SPDX-License-Identifier: MIT
add_library(luxplan_optimize
  src/nnls.cpp
  src/coverage_index.cpp
  src/design.cpp
  src/weighted_problem.cpp
  src/annealing.cpp
  src/baselines.cpp
  src/refinement.cpp
  src/room_targets.cpp
  src/room_design.cpp
)
add_library(luxplan::optimize ALIAS luxplan_optimize)
target_include_directories(luxplan_optimize PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_optimize
  PUBLIC luxplan::transport Eigen3::Eigen
  PRIVATE TBB::tbb NLopt::nlopt $<BUILD_INTERFACE:luxplan_flann> luxplan::warnings
  # An installed luxplan::optimize needs only liblz4 at link time (FLANN is headers); the
  # package's config finds it on the consumer's machine, so the export holds no absolute path.
  INTERFACE $<INSTALL_INTERFACE:luxplan::lz4>)
set_target_properties(luxplan_optimize PROPERTIES EXPORT_NAME optimize POSITION_INDEPENDENT_CODE ON)
