# Tests (GoogleTest through ctest), benchmarks (Google Benchmark, not run by
# ctest) and libFuzzer targets. Test sources mirror the sources they test:
# engine/kinematics/ik.cpp <-> tests/engine/kinematics/ik_test.cpp.

set(STEWART_TEST_OUTPUT_DIR ${CMAKE_BINARY_DIR}/test-output)
# ../shared/data beside the repository holds real recordings (PROVENANCE.md there).
cmake_path(GET PROJECT_SOURCE_DIR PARENT_PATH _stewart_parent_dir)
set(STEWART_SHARED_DATA_DIR ${_stewart_parent_dir}/shared/data)

if(STEWART_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(MAKE_DIRECTORY ${STEWART_TEST_OUTPUT_DIR})

  set(_test_definitions
    STEWART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEWART_TEST_OUTPUT_DIR="${STEWART_TEST_OUTPUT_DIR}")

  file(GLOB_RECURSE STEWART_ENGINE_TEST_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/*_test.cpp)
  if(STEWART_ENGINE_TEST_SOURCES)
    add_executable(stewart_engine_tests ${STEWART_ENGINE_TEST_SOURCES})
    target_link_libraries(stewart_engine_tests PRIVATE stewart_engine GTest::gtest GTest::gmock GTest::gtest_main)
    target_compile_definitions(stewart_engine_tests PRIVATE ${_test_definitions})
    gtest_discover_tests(stewart_engine_tests
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      DISCOVERY_TIMEOUT 60)
  endif()

  # CLI tests run the real `stewart` binary; app/ is added before tests/, so
  # the target is known here whenever the app is part of the build.
  file(GLOB STEWART_APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp)
  if(STEWART_APP_TEST_SOURCES AND TARGET stewart)
    add_executable(stewart_app_tests ${STEWART_APP_TEST_SOURCES})
    target_link_libraries(stewart_app_tests PRIVATE stewart_engine GTest::gtest GTest::gmock GTest::gtest_main)
    target_compile_definitions(stewart_app_tests PRIVATE ${_test_definitions}
      STEWART_CLI="$<TARGET_FILE:stewart>")
    add_dependencies(stewart_app_tests stewart)
    gtest_discover_tests(stewart_app_tests
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      DISCOVERY_TIMEOUT 60)
  elseif(STEWART_APP_TEST_SOURCES)
    message(STATUS "tests/app: no `stewart` target in this build, CLI tests not built")
  endif()

  # Graphics-layer tests, one executable per app library (tests/app/<lib>/*_test.cpp).
  foreach(_lib render window video media workbench gui)
    file(GLOB _lib_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/${_lib}/*_test.cpp)
    if(_lib_tests AND TARGET stewart_${_lib})
      add_executable(stewart_${_lib}_tests ${_lib_tests})
      target_link_libraries(stewart_${_lib}_tests PRIVATE stewart_${_lib} stewart_engine GTest::gtest GTest::gmock
                                                          GTest::gtest_main)
      target_compile_definitions(stewart_${_lib}_tests PRIVATE ${_test_definitions})
      if(_lib STREQUAL "window")
        # Window tests need a display: one ctest test running the whole binary
        # under its own Xvfb server (-a picks a free display number; 24-bit
        # screen, xvfb-run's default is 8-bit; -noreset: the server does not
        # reset when its last client disconnects, so nothing depends on the
        # timing of a test's last window and the next one's connection).
        # Without xvfb-run the binary runs as is and its tests skip when there
        # is no DISPLAY.
        find_program(XVFB_RUN xvfb-run)
        if(XVFB_RUN)
          add_test(NAME window_tests
            COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24 -nolisten tcp -noreset"
                    $<TARGET_FILE:stewart_window_tests>)
        else()
          message(STATUS "tests/app/window: xvfb-run not found, window tests need a DISPLAY or skip")
          add_test(NAME window_tests COMMAND stewart_window_tests)
        endif()
        set_tests_properties(window_tests PROPERTIES
          WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
          TIMEOUT 300
          PROCESSORS 2
          RESOURCE_LOCK xvfb
          SKIP_REGULAR_EXPRESSION "SKIPPED: no display")
      else()
        # Tests that draw with llvmpipe (two threads) and run background jobs
        # beside it claim both cores, so ctest -j2 does not run two of them
        # at once on a two-core machine; the others take one.
        set(_processors 1)
        if(_lib MATCHES "^(render|media|gui)$")
          set(_processors 2)
        endif()
        gtest_discover_tests(stewart_${_lib}_tests
          WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
          DISCOVERY_TIMEOUT 60
          PROPERTIES PROCESSORS ${_processors})
      endif()
    endif()
  endforeach()

  # Panels and the plot widget: ImGui frames without GL (tests/panels).
  file(GLOB _panel_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/panels/*_test.cpp)
  if(_panel_tests AND TARGET stewart_panels)
    add_executable(stewart_panels_tests ${_panel_tests})
    target_link_libraries(stewart_panels_tests PRIVATE stewart_panels stewart_plot GTest::gtest GTest::gmock
                                                       GTest::gtest_main)
    target_compile_definitions(stewart_panels_tests PRIVATE ${_test_definitions})
    gtest_discover_tests(stewart_panels_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()

  # The GUI in a real window under Xvfb (headless GUI tests are in tests/app/gui).
  find_program(XVFB_RUN_FOR_GUI xvfb-run)
  if(TARGET stewart AND XVFB_RUN_FOR_GUI)
    set(_gui_window_dir ${STEWART_TEST_OUTPUT_DIR}/gui-window)
    file(MAKE_DIRECTORY ${_gui_window_dir})
    add_test(NAME gui_window_script
      COMMAND ${XVFB_RUN_FOR_GUI} -a -s "-screen 0 1600x900x24 -nolisten tcp -noreset"
              $<TARGET_FILE:stewart> gui --script ${CMAKE_CURRENT_SOURCE_DIR}/gui/scripts/window_smoke.txt
              --state-dir ${_gui_window_dir}/state --no-recovery --fps --screenshot ${_gui_window_dir}/window.png
              ${PROJECT_SOURCE_DIR}/projects/dlr_8dof.json)
    set_tests_properties(gui_window_script PROPERTIES WORKING_DIRECTORY ${_gui_window_dir} TIMEOUT 600
                                                      PROCESSORS 2 RESOURCE_LOCK xvfb)
  endif()

  # The benchmark guard of .ci/run (scripts/check_bench_targets.py) on
  # synthetic results: it parses every target of the README's Performance
  # tables, passes figures at a target and fails them beyond 2x. Not timed.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME bench_guard_self_test
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_bench_targets.py --self-test
              ${PROJECT_SOURCE_DIR}/README.md)
  endif()

  add_test(NAME engine_include_boundary
    COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${PROJECT_SOURCE_DIR}/engine
            -P ${PROJECT_SOURCE_DIR}/cmake/check_engine_includes.cmake)

  # Outside CI a missing data folder is a skip (a user's clone); under CI
  # (environment variable CI set, as every CI service does) it is a failure.
  set(_data_check ${CMAKE_CURRENT_BINARY_DIR}/check_shared_data.cmake)
  file(WRITE ${_data_check} [=[
if(IS_DIRECTORY "${DATA_DIR}")
  message(STATUS "shared data present: ${DATA_DIR}")
elseif(DEFINED ENV{CI} AND NOT "$ENV{CI}" STREQUAL "" AND NOT "$ENV{CI}" MATCHES "^(0|false|FALSE|no)$")
  message(FATAL_ERROR "shared data folder ${DATA_DIR} is absent; CI must not skip the tests that read it")
else()
  message(STATUS "SKIPPED: shared data folder ${DATA_DIR} is absent (tests that read it skip)")
endif()
]=])
  add_test(NAME data_present
    COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${STEWART_SHARED_DATA_DIR} -P ${_data_check})
  set_tests_properties(data_present PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: shared data")
endif()

if(STEWART_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB STEWART_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(STEWART_BENCH_SOURCES)
    # Run with scripts/bench.sh; deliberately not a ctest test (tests never time).
    add_executable(stewart_bench ${STEWART_BENCH_SOURCES})
    target_link_libraries(stewart_bench PRIVATE stewart_engine benchmark::benchmark_main)
    target_compile_definitions(stewart_bench PRIVATE STEWART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  # Rendering and encoding: a program of its own, run without core pinning so
  # llvmpipe can use its two threads (scripts/bench.sh).
  file(GLOB STEWART_RENDER_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/render/*.cpp)
  if(STEWART_RENDER_BENCH_SOURCES AND TARGET stewart_media)
    add_executable(stewart_render_bench ${STEWART_RENDER_BENCH_SOURCES})
    target_link_libraries(stewart_render_bench PRIVATE stewart_media benchmark::benchmark_main)
    target_compile_definitions(stewart_render_bench PRIVATE STEWART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                            STEWART_TEST_OUTPUT_DIR="${STEWART_TEST_OUTPUT_DIR}")
  endif()
endif()

# Fuzz targets (tests/fuzz/fuzz_targets.hpp): one function per reader, built
# into a libFuzzer binary each in the fuzz build, and replayed over the
# regression corpus tests/fuzz/corpus/ by a normal test in the test build.
set(STEWART_FUZZ_TARGETS
  project_loader:projectLoader
  c3d_reader:c3dReader
  marker_csv_reader:markerCsvReader
  pose_trace_reader:poseTraceReader
  surrogate_reader:surrogateReader
  gui_script_reader:guiScriptReader)
set(STEWART_FUZZ_TARGET_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/project_loader_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/c3d_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/marker_csv_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/pose_trace_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/surrogate_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/gui_script_fuzz.cpp)

if(STEWART_BUILD_TESTS AND TARGET stewart_gui_script)
  add_executable(stewart_fuzz_corpus_tests ${STEWART_FUZZ_TARGET_SOURCES}
                                           ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_replay_test.cpp)
  target_link_libraries(stewart_fuzz_corpus_tests PRIVATE stewart_gui_script stewart_engine GTest::gtest
                                                          GTest::gtest_main)
  target_compile_definitions(stewart_fuzz_corpus_tests PRIVATE ${_test_definitions})
  gtest_discover_tests(stewart_fuzz_corpus_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endif()

if(STEWART_BUILD_FUZZERS)
  # The sanitizer flags for the engine come from the top-level CMakeLists.txt.
  # One library of all targets, one small binary per target (fuzz_<name>).
  add_library(stewart_fuzz_targets STATIC ${STEWART_FUZZ_TARGET_SOURCES})
  target_link_libraries(stewart_fuzz_targets PUBLIC stewart_gui_script stewart_engine)
  add_custom_target(fuzzers)
  foreach(_entry IN LISTS STEWART_FUZZ_TARGETS)
    string(REPLACE ":" ";" _pair ${_entry})
    list(GET _pair 0 _name)
    list(GET _pair 1 _function)
    add_executable(fuzz_${_name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${_name} PRIVATE STEWART_FUZZ_TARGET=${_function})
    target_link_libraries(fuzz_${_name} PRIVATE stewart_fuzz_targets)
    target_compile_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer,address,undefined)
    add_dependencies(fuzzers fuzz_${_name})
  endforeach()
endif()
