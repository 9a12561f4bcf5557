# SPDX-License-Identifier: MIT
# Fuzzing the readers (issue 17): one entry function per reader in a small library, replayed over
# corpus/ and regressions/ as an ordinary test in every build; with LUXPLAN_FUZZ=ON (clang) also
# the libFuzzer binaries fuzz_<target>. tools/fuzz.sh builds and runs those.

add_library(luxplan_fuzz_targets STATIC fuzz_targets.cpp scratch.cpp)
target_include_directories(luxplan_fuzz_targets
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
  PRIVATE "${PROJECT_SOURCE_DIR}/src/io")  # the STEP parser's private header (ifc/step.h)
target_link_libraries(luxplan_fuzz_targets PUBLIC luxplan::io PRIVATE luxplan::warnings)
# The project and luminaire entries lay the shipped examples beside their input.
target_compile_definitions(luxplan_fuzz_targets PRIVATE
  LUXPLAN_FUZZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The probes reader is in luxplan::study, which needs transport and optimize: a library apart.
add_library(luxplan_fuzz_study_targets STATIC fuzz_probes.cpp)
target_link_libraries(luxplan_fuzz_study_targets
  PUBLIC luxplan_fuzz_targets PRIVATE luxplan::study luxplan::warnings)

set(LUXPLAN_FUZZ_CORE_TARGETS ies ldt obj plan project luminaires step ifc)
set(LUXPLAN_FUZZ_TARGETS ${LUXPLAN_FUZZ_CORE_TARGETS} probes)

if(LUXPLAN_BUILD_TESTS)
  # Label "reader": the fast reader tests the ASan stage of tools/setup-and-test.sh runs.
  luxplan_add_test_binary(fuzz_regression_tests
    SOURCES fuzz_regression_test.cpp LIBS luxplan_fuzz_targets LABELS fuzz reader)
  luxplan_add_test_binary(fuzz_study_regression_tests
    SOURCES fuzz_study_regression_test.cpp LIBS luxplan_fuzz_study_targets LABELS fuzz)
endif()

if(LUXPLAN_FUZZ)
  foreach(target IN LISTS LUXPLAN_FUZZ_TARGETS)
    # The entry function's name: "ies" -> fuzzIes.
    string(SUBSTRING "${target}" 0 1 first)
    string(SUBSTRING "${target}" 1 -1 rest)
    string(TOUPPER "${first}" first)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE LUXPLAN_FUZZ_ENTRY=fuzz${first}${rest})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined
                                                  -fno-sanitize-recover=all)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    if(target STREQUAL "probes")
      target_link_libraries(fuzz_${target} PRIVATE luxplan_fuzz_study_targets luxplan::warnings)
    else()
      target_link_libraries(fuzz_${target} PRIVATE luxplan_fuzz_targets luxplan::warnings)
    endif()
  endforeach()
endif()
