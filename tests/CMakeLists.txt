# SPDX-License-Identifier: MIT
find_package(doctest REQUIRED)

# Shared by every suite: doctest's main and small helpers (tests/support).
add_library(tilth_test_support STATIC support/doctest_main.cpp)
target_include_directories(tilth_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tilth_test_support PUBLIC doctest::doctest Tilth::core fmt::fmt)
target_compile_definitions(tilth_test_support PUBLIC
  TILTH_TEST_PLUGIN_DIR="${TILTH_BUILD_PLUGIN_DIR}"
  TILTH_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  TILTH_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  TILTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# tilth_add_test_suite(<folder>): every *.cpp in tests/<folder> becomes one program, run by ctest
# once per doctest test suite so that failures are reported by suite.
function(tilth_add_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target tilth_tests_${folder})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE tilth_test_support ${ARGN})
  tilth_set_warnings(${target})
  add_test(NAME ${folder} COMMAND ${target} --reporters=console --no-intro=true)
  set_tests_properties(${folder} PROPERTIES ENVIRONMENT "TILTH_PLUGIN_PATH=")
endfunction()

add_subdirectory(plugins)
tilth_add_test_suite(core)
tilth_add_test_suite(physics)
if(TARGET tilth_experiments AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/experiments)
  tilth_add_test_suite(experiments tilth_experiments yaml-cpp)
endif()
add_dependencies(tilth_tests_core tilth_test_plugins)
target_compile_definitions(tilth_tests_core PRIVATE TILTH_TEST_BROKEN_PLUGIN_DIR="${TILTH_TEST_BROKEN_PLUGIN_DIR}")
target_compile_definitions(tilth_tests_core PRIVATE TILTH_TEST_SHADOWED_PLUGIN_DIR="${TILTH_TEST_SHADOWED_PLUGIN_DIR}")
target_link_libraries(tilth_tests_physics PRIVATE yaml-cpp)
# Plugins are loaded at run time, so build them before the suites run.
add_dependencies(tilth_test_support tilth_plugin_hertz_mindlin)
if(TARGET tilth_plugin_jkr)
  add_dependencies(tilth_test_support tilth_plugin_jkr)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration/CMakeLists.txt)
  add_subdirectory(calibration)
endif()

# The package works for a consumer: install, find_package, build, run.
if(TILTH_INSTALL)
  add_test(NAME package.install_and_consume
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -P ${CMAKE_CURRENT_SOURCE_DIR}/package/install_and_consume.cmake)
  set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 900)
endif()
