# stewart_window: a GLFW window as the second context backend of the one
# renderer (the GUI draws the engine's Scene with the same SceneRenderer as
# the offscreen path). GLFW loads libGL itself: never link -lGL or
# OpenGL::GL here (libOSMesa, linked by stewart_render, exports the same gl*
# symbols). Every GL function is loaded through WindowContext::getProcAddress.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

add_library(stewart_window STATIC
  window_context.cpp window_context.hpp
  window_renderer.cpp window_renderer.hpp)
target_include_directories(stewart_window PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stewart_window PUBLIC stewart_render stewart_engine PRIVATE PkgConfig::GLFW)
