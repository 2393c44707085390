# SPDX-License-Identifier: MIT

# Header-only target for plugin authors: the ABI and the helpers of tilth/plugin/.
add_library(tilth_plugin_api INTERFACE)
add_library(Tilth::plugin_api ALIAS tilth_plugin_api)
set_target_properties(tilth_plugin_api PROPERTIES EXPORT_NAME plugin_api)
target_include_directories(tilth_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tilth_plugin_api INTERFACE cxx_std_20)
target_compile_definitions(tilth_plugin_api INTERFACE BOOST_DLL_USE_STD_FS)
target_link_libraries(tilth_plugin_api INTERFACE Boost::headers)

add_library(tilth_core SHARED
  src/geometry.cpp
  src/insertion.cpp
  src/materials.cpp
  src/neighbour_list.cpp
  src/observers.cpp
  src/particles.cpp
  src/plugin_host.cpp
  src/scene.cpp
  src/shapes.cpp
  src/simulation.cpp
)
add_library(Tilth::core ALIAS tilth_core)
set_target_properties(tilth_core PROPERTIES
  EXPORT_NAME core
  OUTPUT_NAME tilth
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(tilth_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tilth_core PUBLIC cxx_std_20)
target_link_libraries(tilth_core PUBLIC Tilth::plugin_api Eigen3::Eigen PRIVATE fmt::fmt yaml-cpp OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
# Eigen aligns its fixed-size types by the instruction set it is compiled for; one alignment
# for the library and everything built against it keeps the classes' layout the same when a
# user builds with -mavx2 or -march=native (tilth/types.hpp checks it).
target_compile_definitions(tilth_core PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
tilth_set_warnings(tilth_core)

# The command-line program.
add_executable(tilth cli/main.cpp)
target_link_libraries(tilth PRIVATE Tilth::core fmt::fmt)
set_target_properties(tilth PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
tilth_set_warnings(tilth)

# The virtual experiments and their measurement operators (repose funnel, rod drop, slope);
# the `tilth experiment` verb comes with them.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/experiments/CMakeLists.txt)
  add_subdirectory(experiments)
endif()
if(TARGET tilth_experiments AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/experiment_command.cpp)
  target_sources(tilth PRIVATE cli/experiment_command.cpp)
  target_link_libraries(tilth PRIVATE tilth_experiments)
  target_compile_definitions(tilth PRIVATE TILTH_HAVE_EXPERIMENTS)
endif()
