cmake_minimum_required(VERSION 3.25)
project(StewartWorkbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STEWART_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STEWART_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STEWART_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra)

# Fuzz build (clang): every target is instrumented for libFuzzer coverage and
# built with AddressSanitizer and UBSan; undefined behaviour aborts so the
# fuzzer reports it. The fuzz targets themselves add -fsanitize=fuzzer.
if(STEWART_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STEWART_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

add_subdirectory(engine)
add_subdirectory(app)  # in the fuzz build only the GUI script reader (app/CMakeLists.txt)
if(NOT STEWART_BUILD_FUZZERS)
  add_subdirectory(panels)
endif()

if(STEWART_BUILD_TESTS OR STEWART_BUILD_BENCHMARKS OR STEWART_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()
