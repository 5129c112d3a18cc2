# The engine: model, kinematics, dynamics, simulation, project files and
# jobs. It links Eigen, nlohmann-json, Bullet (double precision) and Ipopt
# only. It never sees the include
# paths of GL, GLFW, OSMesa or ImGui: those packages are found in app/ alone,
# and the check below fails the configure step if one leaks in.
file(GLOB_RECURSE STEWART_ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE STEWART_ENGINE_HEADERS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)

add_library(stewart_engine STATIC ${STEWART_ENGINE_SOURCES} ${STEWART_ENGINE_HEADERS})
target_include_directories(stewart_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stewart_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Bullet's own BulletConfig.cmake is broken on Debian 12 (DESIGN.md): pkg-config.
# Private: only engine/simulation includes Bullet headers (behind a pimpl), so
# BT_USE_DOUBLE_PRECISION never reaches other targets; static linking still
# passes the libraries on.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
target_link_libraries(stewart_engine PRIVATE PkgConfig::BULLET)
# Ipopt 3.11 with MUMPS (coinor-libipopt-dev); only engine/optimization/ipopt_solve.cpp includes it.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_link_libraries(stewart_engine PRIVATE PkgConfig::IPOPT)
target_compile_definitions(stewart_engine PUBLIC
  STEWART_VERSION="${PROJECT_VERSION}")

# Kinematics hot paths: allow the compiler to vectorise the batch IK.
set_source_files_properties(
  ${CMAKE_CURRENT_SOURCE_DIR}/kinematics/ik_batch.cpp
  PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")

# Enforce the engine/graphics boundary.
set(_forbidden_engine_deps glfw imgui osmesa OpenGL GL)
get_target_property(_engine_links stewart_engine LINK_LIBRARIES)
foreach(_lib IN LISTS _engine_links)
  foreach(_bad IN LISTS _forbidden_engine_deps)
    if(_lib MATCHES "${_bad}")
      message(FATAL_ERROR "engine must not link ${_lib}")
    endif()
  endforeach()
endforeach()
# Headers of the graphics packages sit on the default include path
# (/usr/include/GL, /usr/include/GLFW, /usr/include/imgui), so the sources are
# scanned: at configure time here, and on every build and every ctest run.
execute_process(COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
  -P ${PROJECT_SOURCE_DIR}/cmake/check_engine_includes.cmake
  RESULT_VARIABLE _boundary_rc OUTPUT_QUIET)
if(NOT _boundary_rc EQUAL 0)
  message(FATAL_ERROR "engine/ includes a graphics or GUI header; run cmake -P cmake/check_engine_includes.cmake for details")
endif()
add_custom_target(engine_include_boundary ALL
  COMMAND ${CMAKE_COMMAND} -DENGINE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_engine_includes.cmake
  COMMENT "Checking that engine/ includes no GL, GLFW, OSMesa or ImGui header")
