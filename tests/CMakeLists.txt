# SPDX-License-Identifier: MIT
include(GoogleTest)

# Real third-party files live beside the repository (../shared/data); CI lays them out the same way.
get_filename_component(LUXPLAN_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# LABELS: ctest labels of every test the binary holds: its module ("core", "transport", ...),
# and "reader" for the reader tests that tools/setup-and-test.sh also runs under ASan and UBSan.
# Tests of 2 s or more also get "slow" (slow_tests.cmake); the GUI's are "gui;slow".
function(luxplan_add_test_binary name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock
                                        luxplan::warnings)
  target_compile_definitions(${name} PRIVATE
    LUXPLAN_SHARED_DATA_DIR="${LUXPLAN_SHARED_DATA_DIR}"
    LUXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LUXPLAN_CLI_PATH="$<TARGET_FILE:luxplan>")
  if(ARG_LABELS)
    # One "LABELS x" pair per label: gtest_discover_tests passes a list-valued property on
    # unescaped, so "LABELS core;reader" labelled the tests "core" alone (and the ASan run,
    # which takes the label reader, found no test). Repeated, the pairs add up.
    set(properties "")
    foreach(label IN LISTS ARG_LABELS)
      list(APPEND properties LABELS ${label})
    endforeach()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

luxplan_add_test_binary(core_tests
  SOURCES
    core/geometry_test.cpp
    core/obj_reader_test.cpp
    core/plan_reader_test.cpp
    core/project_test.cpp
    core/photometry_test.cpp
    core/photometry_summary_test.cpp
    core/ugr_test.cpp
    core/ies_reader_test.cpp
    core/eulumdat_reader_test.cpp
    core/grid_test.cpp
    core/statistics_test.cpp
    core/glare_test.cpp
    core/requirements_test.cpp
    core/surfaces_test.cpp
    core/ifc_step_test.cpp
    core/ifc_reader_test.cpp
    core/memory_test.cpp
    core/aside_file_test.cpp
    core/error_test.cpp
    core/obj_writer_test.cpp
  LIBS luxplan::io
  LABELS core reader)
# The IFC tests reach the reader's private layers (src/io/ifc/*.h).
target_include_directories(core_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/io")

# The readers' fuzz entries, replayed over their corpora (and libFuzzer binaries with LUXPLAN_FUZZ).
add_subdirectory(fuzz)

# The report library: exports, drawing helpers, and the PDF's text layer (read with pdftotext).
find_program(LUXPLAN_PDFTOTEXT pdftotext)
luxplan_add_test_binary(report_tests
  SOURCES
    report/exports_test.cpp
    report/contours_test.cpp
    report/pdf_report_test.cpp
    report/report_fixture.cpp
  LIBS luxplan::report nlohmann_json::nlohmann_json
  LABELS report)
target_include_directories(report_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/report/src")
target_compile_definitions(report_tests PRIVATE LUXPLAN_PDFTOTEXT="${LUXPLAN_PDFTOTEXT}")

luxplan_add_test_binary(transport_tests
  SOURCES
    transport/direct_light_test.cpp
    transport/patch_mesh_test.cpp
    transport/radiosity_test.cpp
    transport/reference_radiosity_test.cpp
    transport/candidates_test.cpp
    transport/operator_file_test.cpp
    transport/operator_test.cpp
    transport/low_rank_builder_test.cpp
    transport/neighbourhood_test.cpp
    transport/embree_device_test.cpp
  LIBS luxplan::transport luxplan::io embree
  LABELS transport)
# The low-rank builder's, the neighbourhood's and the Embree device's tests reach the
# transport's private headers (transport/src/*.h); the last calls Embree itself.
target_include_directories(transport_tests PRIVATE "${PROJECT_SOURCE_DIR}/transport/src")

luxplan_add_test_binary(cli_tests
  SOURCES
    cli/cli_test.cpp
    cli/report_cli_test.cpp
    cli/ifc_cli_test.cpp
    cli/ifc_export_test.cpp
    cli/design_goal_test.cpp
  LIBS luxplan::io nlohmann_json::nlohmann_json
  LABELS cli)
add_dependencies(cli_tests luxplan)
target_compile_definitions(cli_tests PRIVATE LUXPLAN_PDFTOTEXT="${LUXPLAN_PDFTOTEXT}")

luxplan_add_test_binary(optimize_tests
  SOURCES
    optimize/nnls_test.cpp
    optimize/coverage_index_test.cpp
    optimize/design_test.cpp
  LIBS luxplan::optimize luxplan::io
  LABELS optimize)

luxplan_add_test_binary(study_tests
  SOURCES study/study_test.cpp study/room_selection_test.cpp study/interreflection_reference_test.cpp
          study/count_search_test.cpp study/glare_estimate_test.cpp
  LIBS luxplan::study nlohmann_json::nlohmann_json
  LABELS study)
# The count search's and the glare estimate's tests reach the study's private headers (src/study/src).
target_include_directories(study_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/study/src")
add_dependencies(study_tests luxplan)

# The GUI: driven under xvfb-run (QT_QPA_PLATFORM=offscreen cannot create a GL context). One
# test per process; they share an X server lock so two never start Xvfb at once.
if(LUXPLAN_BUILD_GUI)
  find_program(LUXPLAN_XVFB_RUN xvfb-run REQUIRED)
  add_executable(gui_tests gui/gui_test.cpp)
  target_link_libraries(gui_tests PRIVATE luxplan_gui GTest::gtest nlohmann_json::nlohmann_json luxplan::warnings)
  target_compile_definitions(gui_tests PRIVATE
    LUXPLAN_SHARED_DATA_DIR="${LUXPLAN_SHARED_DATA_DIR}"
    LUXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LUXPLAN_CLI_PATH="$<TARGET_FILE:luxplan>")
  add_dependencies(gui_tests luxplan)
  foreach(test RoomsPanelMatchesCliAnalyzeJson UndoRedoOfLuminaireMoveRestoresNumbers
               EditedTargetIsJudgedAsTheCliJudgesTheSavedProject CancelStopsDesignWithinOneSecond
               OpensEveryIfcFile ApartmentViewMatchesBaseline)
    add_test(NAME Gui.${test}
             COMMAND ${LUXPLAN_XVFB_RUN} -a -s "-screen 0 1920x1200x24" $<TARGET_FILE:gui_tests> --gtest_filter=Gui.${test})
    set_tests_properties(Gui.${test} PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 300 LABELS "gui;slow")
  endforeach()
endif()

# The libraries name settings, never CLI flags (luxplan/core/setting.h).
add_test(NAME Lint.NoCliFlagInTheLibraries
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/lint/no_flags_in_libraries.cmake)
set_tests_properties(Lint.NoCliFlagInTheLibraries PROPERTIES LABELS lint)

# After the discovered tests' own include files (appended above, in order), so the labels of the
# slow ones are set on tests that exist.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/slow_tests.cmake")
