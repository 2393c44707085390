# SPDX-License-Identifier: MIT
# Installs the build into a temporary prefix, builds the embedding example and the
# out-of-tree plugin against that prefix through find_package(Tilth), and runs a scene that
# uses the out-of-tree plugin with the installed tilth program.
# Inputs: -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=...
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()

run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/tilth/simulation.hpp include/tilth/plugin/contact_model.hpp bin/tilth)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "install is missing ${file}")
  endif()
endforeach()
file(GLOB_RECURSE configs ${prefix}/*/TilthConfig.cmake)
file(GLOB_RECURSE installed_plugins ${prefix}/*/tilth/plugins/tilth_hertz_mindlin.so)
if(NOT configs OR NOT installed_plugins)
  message(FATAL_ERROR "install is missing TilthConfig.cmake or the plugin folder")
endif()

# Builds examples/`example` in `build_dir` against the installed prefix; further arguments go
# to its configure step.
function(build_example example build_dir)
  string(JOIN " " what ${example} ${ARGN})
  run_step("configure ${what}" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/${example} -B ${build_dir}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${ARGN})
  run_step("build ${what}" ${CMAKE_COMMAND} --build ${build_dir} -j2)
endfunction()
foreach(example embedding out_of_tree_plugin)
  build_example(${example} ${WORK_DIR}/${example})
endforeach()

# A version the package must refuse (SameMajorVersion).
file(WRITE ${WORK_DIR}/too_new/CMakeLists.txt
  "cmake_minimum_required(VERSION 3.25)\nproject(too_new LANGUAGES CXX)\nfind_package(Tilth 1.0 CONFIG REQUIRED)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${WORK_DIR}/too_new -B ${WORK_DIR}/too_new/build -DCMAKE_PREFIX_PATH=${prefix}
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "find_package(Tilth 1.0) accepted version 0.1")
endif()

# The installed program runs a scene with the third-party model, found on TILTH_PLUGIN_PATH.
run_step("run the out-of-tree plugin's scene"
  ${CMAKE_COMMAND} -E env TILTH_PLUGIN_PATH=${WORK_DIR}/out_of_tree_plugin
  ${prefix}/bin/tilth run ${SOURCE_DIR}/examples/out_of_tree_plugin/scene.yaml --out ${WORK_DIR}/scene_out)
if(NOT EXISTS ${WORK_DIR}/scene_out/summary.yaml OR NOT EXISTS ${WORK_DIR}/scene_out/frames/particles.pvd)
  message(FATAL_ERROR "the scene wrote no summary or frames")
endif()
file(READ ${WORK_DIR}/scene_out/summary.yaml summary)
if(NOT summary MATCHES "particles: 300")
  message(FATAL_ERROR "unexpected summary:\n${summary}")
endif()
run_step("list plugins" ${CMAKE_COMMAND} -E env TILTH_PLUGIN_PATH=${WORK_DIR}/out_of_tree_plugin ${prefix}/bin/tilth plugins)
if(NOT step_output MATCHES "linear_cohesion" OR NOT step_output MATCHES "hertz_mindlin")
  message(FATAL_ERROR "tilth plugins does not list both models:\n${step_output}")
endif()

# tilth_add_plugin(... INSTALL DESTINATION dir): a relative folder is under the plugin project's
# own install prefix (without DESTINATION the plugin goes to the installed tilth's plugin folder).
set(own_dir ${WORK_DIR}/own_destination)
file(WRITE ${own_dir}/CMakeLists.txt
  "cmake_minimum_required(VERSION 3.25)\nproject(own_destination LANGUAGES CXX)\nfind_package(Tilth 0.1 CONFIG REQUIRED)\n"
  "tilth_add_plugin(own_cohesion SOURCES ${SOURCE_DIR}/examples/out_of_tree_plugin/linear_cohesion.cpp INSTALL DESTINATION lib/my_plugins)\n")
run_step("configure a plugin installed to a folder of its own" ${CMAKE_COMMAND} -S ${own_dir} -B ${own_dir}/build
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run_step("build it" ${CMAKE_COMMAND} --build ${own_dir}/build -j2)
run_step("install it" ${CMAKE_COMMAND} --install ${own_dir}/build --prefix ${own_dir}/prefix)
if(NOT EXISTS ${own_dir}/prefix/lib/my_plugins/tilth_own_cohesion.so)
  message(FATAL_ERROR "tilth_add_plugin(... INSTALL DESTINATION lib/my_plugins) did not install under the project's prefix")
endif()

# The embedding example built in `build_dir` finds the installed Hertz-Mindlin plugin next to
# the installed core; `draft` is the line of its mean draft force.
function(run_embedding what build_dir)
  run_step("${what}" ${CMAKE_COMMAND} -E env TILTH_PLUGIN_PATH=
    ${build_dir}/soil_bin_draft --particles 150 --settle 0.05 --drag 0.01)
  string(REGEX MATCH "mean draft force[^\n]*" line "${step_output}")
  if(NOT line)
    message(FATAL_ERROR "the embedding example printed no draft force:\n${step_output}")
  endif()
  set(draft "${line}" PARENT_SCOPE)
endfunction()
run_embedding("run the embedding example" ${WORK_DIR}/embedding)
set(default_draft "${draft}")
# Its options: --help prints the usage, an unknown or valueless option is refused (each used to
# run the default 3,000-sphere job).
run_step("embedding example --help" ${WORK_DIR}/embedding/soil_bin_draft --help)
if(NOT step_output MATCHES "usage: soil_bin_draft")
  message(FATAL_ERROR "soil_bin_draft --help printed no usage:\n${step_output}")
endif()
foreach(bad "--bogus;unknown option --bogus" "--settle;--settle needs a value")
  list(GET bad 0 option)
  list(GET bad 1 expected)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env TILTH_PLUGIN_PATH= timeout 20 ${WORK_DIR}/embedding/soil_bin_draft --particles 150 ${option}
                  RESULT_VARIABLE bad_status OUTPUT_VARIABLE bad_output ERROR_VARIABLE bad_output)
  if(NOT bad_status EQUAL 1 OR NOT bad_output MATCHES "${expected}")
    message(FATAL_ERROR "soil_bin_draft --particles 150 ${option}: exit ${bad_status}, expected 1 and '${expected}':\n${bad_output}")
  endif()
endforeach()

# A user who builds with -mavx2, where Eigen would align its fixed-size types to 32 bytes
# instead of 16, must get the library's layout of its classes (tilth/types.hpp, the
# Tilth::core target's EIGEN_MAX_STATIC_ALIGN_BYTES): the same draft force, digit for digit.
cmake_host_system_information(RESULT platform QUERY OS_PLATFORM)
set(cpu_flags "")
if(EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo cpu_flags)
endif()
if(platform MATCHES "x86_64|AMD64" AND cpu_flags MATCHES "avx2")
  build_example(embedding ${WORK_DIR}/embedding_avx2 -DCMAKE_CXX_FLAGS=-mavx2)
  run_embedding("run the embedding example built with -mavx2" ${WORK_DIR}/embedding_avx2)
  if(NOT draft STREQUAL default_draft)
    message(FATAL_ERROR "built with -mavx2 the embedding example printed \"${draft}\", built without \"${default_draft}\"")
  endif()
else()
  message(STATUS "no AVX2 here: the -mavx2 build of the embedding example is not tried")
endif()
