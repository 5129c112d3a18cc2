# Dear ImGui panels, one per file, each a function over state the application
# owns (app/workbench/app_state.hpp). The plot widget is a library of its own
# (it needs ImGui only), so tests can drive it without the workbench.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(stewart_plot STATIC plot_widget.cpp plot_widget.hpp plot_ticks.cpp plot_ticks.hpp)
target_include_directories(stewart_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stewart_plot PUBLIC PkgConfig::IMGUI)

if(TARGET stewart_workbench)
  file(GLOB STEWART_PANEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_panel.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/widgets.cpp ${CMAKE_CURRENT_SOURCE_DIR}/panel_list.cpp)
  add_library(stewart_panels STATIC ${STEWART_PANEL_SOURCES})
  target_include_directories(stewart_panels PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(stewart_panels PUBLIC stewart_workbench stewart_media stewart_plot PkgConfig::IMGUI)
endif()
