# SPDX-License-Identifier: MIT
# luxplan-gui — the desktop app (Qt5 widgets + VTK view). Everything but main() is in a static
# library so that the GUI tests drive the same window.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Concurrent)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersCore FiltersSources GUISupportQt InteractionStyle RenderingCore
  RenderingOpenGL2 RenderingAnnotation RenderingFreeType)

add_library(luxplan_gui STATIC
  main_window.cpp
  scene_view.cpp
  colour_scale.cpp
  rooms_panel.cpp
  luminaires_panel.cpp
  polar_plot.cpp
  edit_commands.cpp
  design_dialog.cpp
  task_runner.cpp
)
set_target_properties(luxplan_gui PROPERTIES AUTOMOC ON)
target_include_directories(luxplan_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(luxplan_gui
  PUBLIC luxplan::study Qt5::Widgets Qt5::Concurrent ${VTK_LIBRARIES}
  PRIVATE luxplan::warnings)
vtk_module_autoinit(TARGETS luxplan_gui MODULES ${VTK_LIBRARIES})

add_executable(luxplan-gui main.cpp)
target_link_libraries(luxplan-gui PRIVATE luxplan_gui luxplan::warnings)
install(TARGETS luxplan-gui RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
