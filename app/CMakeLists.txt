# Executables and the graphics layer. The CLI needs no display: it links the
# engine, CLI11 and fmt only (never GL, GLFW, OSMesa or ImGui), so it runs on
# headless CI machines. The graphics layer lives in libraries of its own:
# render/ (OSMesa offscreen context, OpenGL 3.3 core scene renderer, images)
# and video/ (MP4 through FFmpeg's libraries).
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)

file(GLOB STEWART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(stewart ${STEWART_CLI_SOURCES})
target_link_libraries(stewart PRIVATE stewart_engine CLI11::CLI11 fmt::fmt)

foreach(_stewart_app_library render video)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_stewart_app_library}/CMakeLists.txt)
    add_subdirectory(${_stewart_app_library})
  endif()
endforeach()
