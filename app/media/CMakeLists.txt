# stewart_media: trajectories to motion videos and frames, and the runner of
# the `render` job kind; joins the engine's scene builder with stewart_render
# and stewart_video. The CLI and the GUI link it.
file(GLOB STEWART_MEDIA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stewart_media STATIC ${STEWART_MEDIA_SOURCES})
target_include_directories(stewart_media PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stewart_media PUBLIC stewart_render stewart_video stewart_engine)
