# SPDX-License-Identifier: MIT
# Benchmarks print a table and one JSON line; they are never run as tests.
# The bare-Embree baseline is measured here, so this one program uses Embree directly.
add_executable(direct_light_bench direct_light_bench.cpp)
target_link_libraries(direct_light_bench PRIVATE luxplan::io luxplan::transport embree TBB::tbb
                                                  fmt::fmt luxplan::warnings)
target_compile_definitions(direct_light_bench PRIVATE
  LUXPLAN_BENCH_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/data/office_floor/office_floor.luxplan.json")

add_executable(radiosity_bench radiosity_bench.cpp)
target_link_libraries(radiosity_bench PRIVATE luxplan::io luxplan::transport fmt::fmt luxplan::warnings)
target_compile_definitions(radiosity_bench PRIVATE
  LUXPLAN_BENCH_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/data/apartment/apartment.luxplan.json")

add_executable(operator_bench operator_bench.cpp)
target_link_libraries(operator_bench PRIVATE luxplan::io luxplan::transport embree TBB::tbb fmt::fmt
                                             luxplan::warnings)
target_compile_definitions(operator_bench PRIVATE
  LUXPLAN_BENCH_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/data/apartment/apartment.luxplan.json")

add_executable(coverage_index_bench coverage_index_bench.cpp)
target_link_libraries(coverage_index_bench PRIVATE luxplan::optimize fmt::fmt luxplan::warnings)

add_executable(locality_bench locality_bench.cpp)
target_link_libraries(locality_bench PRIVATE luxplan::io luxplan::transport fmt::fmt luxplan::warnings)
target_compile_definitions(locality_bench PRIVATE
  LUXPLAN_BENCH_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/data/office_floor/office_floor.luxplan.json")

add_executable(ifc_read_bench ifc_read_bench.cpp)
target_link_libraries(ifc_read_bench PRIVATE luxplan::io fmt::fmt luxplan::warnings)
get_filename_component(LUXPLAN_BENCH_IFC_DIR "${PROJECT_SOURCE_DIR}/../shared/data/ifc" ABSOLUTE)
target_compile_definitions(ifc_read_bench PRIVATE LUXPLAN_BENCH_IFC_DIR="${LUXPLAN_BENCH_IFC_DIR}")
