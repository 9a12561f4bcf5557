# SPDX-License-Identifier: MIT
# luxplan::transport — ray casting (Embree, kept private to this module) and light transport.
add_library(luxplan_transport
  src/ray_caster.cpp
  src/embree_device.cpp
  src/direct_light.cpp
  src/solids.cpp
  src/patch_region.cpp
  src/facing_rooms.cpp
  src/patch_mesh.cpp
  src/region_outline.cpp
  src/hierarchy.cpp
  src/radiosity_links.cpp
  src/radiosity_solve.cpp
  src/form_factor.cpp
  src/reference_radiosity.cpp
  src/candidates.cpp
  src/operator_file.cpp
  src/low_rank_blocks.cpp
  src/low_rank_builder.cpp
  src/neighbourhood.cpp
  src/near_candidates.cpp
  src/operator.cpp
  src/operator_aside.cpp
  src/light_cache_aside.cpp
)
add_library(luxplan::transport ALIAS luxplan_transport)
target_include_directories(luxplan_transport PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(luxplan_transport
  PUBLIC luxplan::core luxplan::photometry
  PRIVATE embree TBB::tbb CGAL::CGAL OpenMeshCore luxplan::warnings)
set_target_properties(luxplan_transport PROPERTIES EXPORT_NAME transport POSITION_INDEPENDENT_CODE ON)
