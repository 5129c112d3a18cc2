# stewart_gui: the GUI shell. Dear ImGui (Debian's libimgui: core, GLFW
# backend, imgui_stdlib) with its OpenGL 3 renderer backend compiled here from
# the package's backend source and loaded through a getproc (the prebuilt one
# dlopens libGL, which fails under OSMesa; DESIGN.md). One GuiApp, two
# backends: a GLFW window, or an OSMesa offscreen framebuffer (--headless).
# The script reader needs neither GL nor ImGui: a library of its own, which
# the fuzz build (no graphics at all) links into its GUI script harness.
add_library(stewart_gui_script STATIC script.cpp script.hpp)
target_include_directories(stewart_gui_script PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stewart_gui_script PUBLIC stewart_engine)
if(STEWART_BUILD_FUZZERS)
  return()
endif()

pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

set(_imgui_backend_source /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp)
if(NOT EXISTS ${_imgui_backend_source})
  message(FATAL_ERROR "${_imgui_backend_source} not found: install libimgui-dev (scripts/install-deps.sh)")
endif()

add_library(stewart_gui STATIC
  gui_app.cpp gui_app.hpp
  gui_runner.cpp gui_runner.hpp
  imgui_gl_backend.cpp imgui_gl_backend.hpp
  viewport.cpp viewport.hpp)
target_include_directories(stewart_gui PUBLIC ${PROJECT_SOURCE_DIR})
set_source_files_properties(imgui_gl_backend.cpp PROPERTIES
  COMPILE_DEFINITIONS "STEWART_IMGUI_OPENGL3_BACKEND=\"${_imgui_backend_source}\""
  INCLUDE_DIRECTORIES "/usr/include/imgui/backends"
  COMPILE_OPTIONS "-Wno-unused-parameter;-Wno-missing-field-initializers")
target_link_libraries(stewart_gui
  PUBLIC stewart_gui_script stewart_panels stewart_workbench stewart_render stewart_window
  PRIVATE PkgConfig::IMGUI PkgConfig::GLFW)
