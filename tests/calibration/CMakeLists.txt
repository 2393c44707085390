# SPDX-License-Identifier: MIT
# Tests of the calibration statistics toolkit and the tilth-calibrate program.
if(NOT TARGET tilth_calibration_stats OR NOT TARGET tilth-calibrate)
  message(STATUS "calibration tests skipped: the calibration example is not built (TILTH_BUILD_EXAMPLES)")
  return()
endif()

get_target_property(TILTH_PAPER_DATA_DIR tilth_calibration_stats TILTH_PAPER_DATA_DIR)

file(GLOB TILTH_CALIBRATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The run store and the runner are also used in-process (test_store.cpp, test_runner.cpp), so
# their sources are compiled in.
set(TILTH_CAMPAIGN_SOURCE_DIR ${PROJECT_SOURCE_DIR}/examples/calibration/campaign)
add_executable(tilth_calibration_tests ${TILTH_CALIBRATION_TEST_SOURCES} ${TILTH_CAMPAIGN_SOURCE_DIR}/store.cpp
  ${TILTH_CAMPAIGN_SOURCE_DIR}/runner.cpp)
target_include_directories(tilth_calibration_tests PRIVATE ${TILTH_CAMPAIGN_SOURCE_DIR})
target_link_libraries(tilth_calibration_tests PRIVATE Tilth::calibration_stats Tilth::experiments doctest::doctest Eigen3::Eigen
  fmt::fmt Boost::headers yaml-cpp)
target_compile_definitions(tilth_calibration_tests PRIVATE
  TILTH_PAPER_DATA_DIR="${TILTH_PAPER_DATA_DIR}"
  TILTH_CALIBRATE_EXE="$<TARGET_FILE:tilth-calibrate>"
  TILTH_CAMPAIGN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TILTH_CAMPAIGN_TEST_WORK="${CMAKE_CURRENT_BINARY_DIR}/campaign-work")
# The campaign suites read the run store directly, and run mpirun when the program has MPI.
find_package(SQLite3 REQUIRED)
target_link_libraries(tilth_calibration_tests PRIVATE SQLite::SQLite3)
get_target_property(TILTH_CALIBRATE_HAVE_MPI tilth-calibrate TILTH_HAVE_MPI)
if(TILTH_CALIBRATE_HAVE_MPI)
  target_compile_definitions(tilth_calibration_tests PRIVATE TILTH_CALIBRATION_HAVE_MPI=1 TILTH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(tilth_calibration_tests tilth-calibrate)
tilth_set_warnings(tilth_calibration_tests)

# One ctest entry per doctest suite.
foreach(suite designs models json_csv anova paper_pb paper_bbd steepest optimize plots cli gaussian_process store runner)
  add_test(NAME calibration.${suite} COMMAND tilth_calibration_tests --test-suite=${suite} --no-version)
  set_tests_properties(calibration.${suite} PROPERTIES LABELS calibration TIMEOUT 120)
endforeach()

# The DEM campaign suites run simulations: one at a time (they share the work folder and the
# cores), the uninterrupted tiny campaign of `campaign` being the reference of the others.
foreach(suite campaign resume mpi)
  add_test(NAME calibration.${suite} COMMAND tilth_calibration_tests --test-suite=${suite} --no-version)
  set_tests_properties(calibration.${suite} PROPERTIES LABELS "calibration;campaign" TIMEOUT 600
    RESOURCE_LOCK tilth_calibration_campaign)
endforeach()
set_tests_properties(calibration.campaign PROPERTIES FIXTURES_SETUP tilth_campaign_reference)
set_tests_properties(calibration.resume calibration.mpi PROPERTIES FIXTURES_REQUIRED tilth_campaign_reference)

# The gap diagnosis on the analytic stand-in (minutes), and a small twin suite through the
# command line: generate, diagnose (with the repose-angle-only ablation), score.
add_test(NAME calibration.diagnosis COMMAND tilth_calibration_tests --test-suite=diagnosis --no-version)
# About 400 s alone on a 2-core machine; beside the other long tests and another job it
# took more than 900 s once: the limit guards against a hang, not against a busy machine.
set_tests_properties(calibration.diagnosis PROPERTIES LABELS "calibration;diagnosis" TIMEOUT 1800)
add_test(NAME calibration.twin_suite
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tilth-calibrate> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/twin-suite
          -P ${CMAKE_CURRENT_SOURCE_DIR}/twin_suite.cmake)
# About 6 min alone; 900 s ran out beside a DEM campaign and builds on the 2 cores (a guard
# against a hang, not a speed check).
set_tests_properties(calibration.twin_suite PROPERTIES LABELS "calibration;diagnosis" TIMEOUT 1800)
add_test(NAME calibration.diagnose_dem
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tilth-calibrate> -DSUITE=${CMAKE_CURRENT_SOURCE_DIR}/data/diagnosis_dem_tiny.yaml
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/diagnose-dem -P ${CMAKE_CURRENT_SOURCE_DIR}/diagnose_dem.cmake)
set_tests_properties(calibration.diagnose_dem PROPERTIES LABELS "calibration;diagnosis;campaign" TIMEOUT 1200
  RESOURCE_LOCK tilth_calibration_campaign)
