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

# --- The DEM calibration campaign (campaign/): store, runner, stages, report, MPI ---------
# Needs the virtual experiments (Tilth::experiments) and SQLite (Debian: libsqlite3-dev).
# MPI (Debian: libopenmpi-dev openmpi-bin) is optional: without it the program builds and
# runs campaigns on one machine only.
find_package(SQLite3 REQUIRED)
find_package(MPI COMPONENTS CXX)
# The embedded default campaigns and the paper's measurements, compiled into the program.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/paper_small.yaml TILTH_EMBEDDED_PAPER_SMALL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/paper_full.yaml TILTH_EMBEDDED_PAPER_FULL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/paper_measurements.yaml TILTH_EMBEDDED_PAPER_MEASUREMENTS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/campaigns/diagnosis_dem_small.yaml TILTH_EMBEDDED_DIAGNOSIS_DEM_SMALL)
set(TILTH_EMBEDDED_PAPER_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data/paper)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  campaigns/paper_small.yaml campaigns/paper_full.yaml campaigns/paper_measurements.yaml campaigns/diagnosis_dem_small.yaml)
configure_file(campaign/embedded_campaigns.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_campaigns.hpp @ONLY)

# The build the run store records beside each run (tilth's version, git commit, compiler, build
# type), regenerated at every build since a commit needs no reconfigure. One header per
# configuration, so that a multi-config generator's Debug and Release builds each name their own.
set(TILTH_BUILD_ID_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/$<IF:$<CONFIG:>,no-build-type,$<CONFIG>>)
add_custom_target(tilth_calibrate_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${TILTH_BUILD_ID_DIR}/build_id.hpp
          "-DDESCRIPTION=tilth ${PROJECT_VERSION}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, $<IF:$<CONFIG:>,no build type,$<CONFIG>>"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign/build_id.cmake
  BYPRODUCTS ${TILTH_BUILD_ID_DIR}/build_id.hpp
  VERBATIM)

file(GLOB TILTH_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/campaign/*.cpp)
target_sources(tilth-calibrate PRIVATE ${TILTH_CAMPAIGN_SOURCES})
# The build id's folder first: a build tree from before it had one holds an older build_id.hpp
# in generated/, beside the embedded campaigns' header.
target_include_directories(tilth-calibrate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/campaign ${TILTH_BUILD_ID_DIR}
                                                   ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tilth-calibrate PRIVATE Tilth::experiments SQLite::SQLite3 yaml-cpp)
add_dependencies(tilth-calibrate tilth_calibrate_build_id)
if(MPI_CXX_FOUND)
  target_link_libraries(tilth-calibrate PRIVATE MPI::MPI_CXX)
  target_compile_definitions(tilth-calibrate PRIVATE TILTH_CALIBRATION_HAVE_MPI=1)
  set_property(TARGET tilth-calibrate PROPERTY TILTH_HAVE_MPI ON)
  message(STATUS "tilth-calibrate: MPI back end on (${MPI_CXX_LIBRARIES})")
else()
  set_property(TARGET tilth-calibrate PROPERTY TILTH_HAVE_MPI OFF)
  message(STATUS "tilth-calibrate: MPI not found, built without the MPI back end")
endif()
