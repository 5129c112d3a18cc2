# Executables and the graphics layer. The CLI needs no display: it links the
# engine, CLI11 and fmt only (never GL, GLFW, OSMesa or ImGui), so it runs on
# headless CI machines. Later issues add the renderer library and the GUI here.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)

file(GLOB STEWART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(stewart ${STEWART_CLI_SOURCES})
target_link_libraries(stewart PRIVATE stewart_engine CLI11::CLI11 fmt::fmt)
