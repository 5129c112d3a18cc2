# Executables and the graphics layer, in libraries of their own:
#   render/  OSMesa offscreen context, OpenGL 3.3 core scene and chart renderer, images;
#   video/   H.264 MP4 through FFmpeg's libraries;
#   media/   trajectories to videos and frames, the `render` job runner;
#   workbench/ the GUI application's state (document, undo, autosave, jobs), no GL;
#   gui/     the GUI shell: ImGui frame, viewport, window and headless backends, scripts.
# The CLI needs no display: offscreen rendering goes through OSMesa (llvmpipe),
# never through libGL, GLFW or a window system.
if(STEWART_BUILD_FUZZERS)
  # The fuzz build has no graphics: of app/ it needs only the GUI's script reader.
  add_subdirectory(gui)
  return()
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)

foreach(_stewart_app_library render window video media workbench gui)
  add_subdirectory(${_stewart_app_library})
endforeach()

file(GLOB STEWART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(stewart ${STEWART_CLI_SOURCES})
target_link_libraries(stewart PRIVATE stewart_gui stewart_media stewart_engine CLI11::CLI11 fmt::fmt)
