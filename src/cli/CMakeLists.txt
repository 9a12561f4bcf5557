# SPDX-License-Identifier: MIT
add_executable(luxplan
  main.cpp
  analyze_command.cpp
  luminaire_command.cpp
  operator_command.cpp
  design_command.cpp
  report_outputs.cpp
  room_table.cpp
  info_command.cpp
  convert_command.cpp
  terminal.cpp
  model_options.cpp
  export_ifc_command.cpp
  flags.cpp
)
target_link_libraries(luxplan PRIVATE luxplan::study CLI11::CLI11 fmt::fmt
                                      spdlog::spdlog luxplan::warnings)
install(TARGETS luxplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
