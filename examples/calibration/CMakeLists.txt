# SPDX-License-Identifier: MIT
# The statistics half of the calibration example: designs of experiments, response-surface
# models and their ANOVA, steepest ascent, optimisation to a target, and the figures.
#   Tilth::calibration_stats  static library (headers in stats/include/tilth_calibrate/)
#   tilth-calibrate           the command-line program (one source file per verb in src/)

# Debian's libnlopt-cxx-dev installs two package configurations named NLopt (nlopt/ and
# nlopt_cxx/); either provides <nlopt.hpp>, whose C++ wrapper is header-only over the C API.
find_package(NLopt CONFIG REQUIRED)
if(TARGET NLopt::nlopt)
  set(TILTH_NLOPT_TARGET NLopt::nlopt)
elseif(TARGET NLopt::nlopt_cxx)
  set(TILTH_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  message(FATAL_ERROR "NLopt was found but defines neither NLopt::nlopt nor NLopt::nlopt_cxx")
endif()

file(GLOB TILTH_CALIBRATION_STATS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stats/*.cpp)
add_library(tilth_calibration_stats STATIC ${TILTH_CALIBRATION_STATS_SOURCES})
add_library(Tilth::calibration_stats ALIAS tilth_calibration_stats)
target_compile_features(tilth_calibration_stats PUBLIC cxx_std_20)
target_include_directories(tilth_calibration_stats PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/stats/include>)
target_link_libraries(tilth_calibration_stats
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE Boost::headers ${TILTH_NLOPT_TARGET})
set_target_properties(tilth_calibration_stats PROPERTIES POSITION_INDEPENDENT_CODE ON)
tilth_set_warnings(tilth_calibration_stats)
# Where the seed paper's tables live, for the tests (read with get_target_property).
set_property(TARGET tilth_calibration_stats PROPERTY TILTH_PAPER_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data/paper)

file(GLOB TILTH_CALIBRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(tilth-calibrate ${TILTH_CALIBRATE_SOURCES})
target_link_libraries(tilth-calibrate PRIVATE Tilth::calibration_stats fmt::fmt)
tilth_set_warnings(tilth-calibrate)
