# stewart_workbench: what the GUI application owns, without ImGui or GL: the
# project document with undo/redo and atomic saves, autosave recovery and the
# recent-files list, the log, background jobs and playable motions. Tested
# directly (tests/app/workbench).
add_library(stewart_workbench STATIC
  app_state.cpp app_state.hpp
  background_job.cpp background_job.hpp
  comparison.cpp comparison.hpp
  document.cpp document.hpp
  log.cpp log.hpp
  motion.cpp motion.hpp
  session_files.cpp session_files.hpp)
target_include_directories(stewart_workbench PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(stewart_workbench PUBLIC stewart_engine Threads::Threads)
