# SPDX-License-Identifier: MIT
add_executable(luxplan
  main.cpp
  analysis.cpp
  analyze_command.cpp
  luminaire_command.cpp
  operator_command.cpp
  operator_study.cpp
  design_command.cpp
  report_builder.cpp
  report_outputs.cpp
  info_command.cpp
  terminal.cpp
)
target_link_libraries(luxplan PRIVATE luxplan::core luxplan::report luxplan::transport luxplan::optimize CLI11::CLI11 fmt::fmt
                                      spdlog::spdlog luxplan::warnings)
install(TARGETS luxplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
