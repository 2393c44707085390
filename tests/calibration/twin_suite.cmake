# SPDX-License-Identifier: MIT
# A small twin suite through the command line on the analytic stand-in: twin generate, twin
# diagnose (with the repose-angle-only ablation), twin score; then the figures the diagnosis
# must reach on it, read from the score's summary.json. Seed 424242 is used by no other test
# and by neither figure suite of the README. Run by ctest with -DPROGRAM=... -DWORK_DIR=...
file(REMOVE_RECURSE "${WORK_DIR}")
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
run_step(${PROGRAM} twin generate --simulator analytic --cases 8 --seed 424242 --out "${WORK_DIR}")
# The answers are sealed apart: no case folder holds them.
file(GLOB_RECURSE leaked "${WORK_DIR}/case-*/answers*")
if(leaked)
  message(FATAL_ERROR "answers inside the case folders: ${leaked}")
endif()
run_step(${PROGRAM} twin diagnose "${WORK_DIR}" --ablation --bootstrap 30 --quiet)
# --resume keeps finished cases (a marker in one report survives) and redoes one whose
# diagnosis is missing, as after a kill.
file(WRITE "${WORK_DIR}/case-001/diagnosis/report.md" "kept by --resume\n")
file(REMOVE_RECURSE "${WORK_DIR}/case-002/diagnosis")
run_step(${PROGRAM} twin diagnose "${WORK_DIR}" --ablation --bootstrap 30 --quiet --resume)
file(READ "${WORK_DIR}/case-001/diagnosis/report.md" kept)
if(NOT kept STREQUAL "kept by --resume\n")
  message(FATAL_ERROR "twin diagnose --resume diagnosed case-001 again")
endif()
if(NOT EXISTS "${WORK_DIR}/case-002/diagnosis/diagnosis.json")
  message(FATAL_ERROR "twin diagnose --resume did not diagnose the case without a diagnosis")
endif()
# A case diagnosed by another method revision (here: before revisions were recorded) is
# diagnosed again, so a suite's cases agree.
file(READ "${WORK_DIR}/case-003/diagnosis/diagnosis.json" older_json)
string(JSON older_json REMOVE "${older_json}" method_revision)
file(WRITE "${WORK_DIR}/case-003/diagnosis/diagnosis.json" "${older_json}")
file(WRITE "${WORK_DIR}/case-003/diagnosis/report.md" "of an older method\n")
run_step(${PROGRAM} twin diagnose "${WORK_DIR}" --ablation --bootstrap 30 --quiet --resume)
file(READ "${WORK_DIR}/case-003/diagnosis/report.md" redone)
file(READ "${WORK_DIR}/case-001/diagnosis/report.md" kept)
if(redone STREQUAL "of an older method\n" OR NOT kept STREQUAL "kept by --resume\n")
  message(FATAL_ERROR "twin diagnose --resume kept a case of another method revision, or redid one of this")
endif()
file(GLOB_RECURSE partial "${WORK_DIR}/*.part")
if(partial)
  message(FATAL_ERROR "temporary files left behind: ${partial}")
endif()
# A measurement in another unit than the simulator reports is refused before any simulation,
# not compared as if it were in the simulator's.
set(units_dir "${WORK_DIR}-units")
file(REMOVE_RECURSE "${units_dir}")
file(WRITE "${units_dir}/measured.yaml" "source: physical\nrecords:\n  - experiment: rod-drop\n    conditions: {drop_height: 0.2}\n"
                                        "    observables:\n      insertion_depth: {value: 22, sd: 1, n: 1, unit: mm}\n")
expect_refused("a measurement in mm against a simulator in m" "measured.yaml:3: rod-drop/insertion_depth: the file gives it in 'mm', the simulator reports it in 'm'"
               ${PROGRAM} diagnose "${units_dir}/measured.yaml" --simulator analytic --out "${units_dir}/out" --quiet)
# Two records of one simulated observable are refused (they would count it twice); an sd given
# with --sd is said in the report and the JSON; a candidate listed twice and a twin without
# noise are refused.
file(WRITE "${units_dir}/twice.yaml" "source: physical\nrecords:\n  - experiment: slope-friction\n    conditions: {tilt_rate: 0.5}\n"
                                     "    observables:\n      sliding_angle: {value: 22, sd: 1, n: 1, unit: deg}\n"
                                     "  - experiment: slope-friction\n    conditions: {tilt_rate: 5}\n"
                                     "    observables:\n      sliding_angle: {value: 25, sd: 1, n: 1, unit: deg}\n")
expect_refused("two records of one observable" "twice.yaml:7: slope-friction/sliding_angle is measured by two records"
               ${PROGRAM} diagnose "${units_dir}/twice.yaml" --simulator analytic --out "${units_dir}/twice" --quiet)
file(READ "${WORK_DIR}/case-003/measurements.yaml" case_measured)
string(REGEX REPLACE "(repose_angle: {value: [-0-9.e+]+, )sd: [-0-9.e+]+" "\\1sd: null" no_sd "${case_measured}")
file(WRITE "${units_dir}/no_sd.yaml" "${no_sd}")
run_step(${PROGRAM} diagnose "${units_dir}/no_sd.yaml" --simulator analytic --out "${units_dir}/assumed" --sd repose_angle=0.7 --bootstrap 0
         --no-confirm --quiet)
file(READ "${units_dir}/assumed/report.md" assumed_report)
file(READ "${units_dir}/assumed/diagnosis.json" assumed_json)
if(NOT assumed_report MATCHES "Note: [^\n]*sd 0.7 deg is assumed \\(--sd\\)" OR NOT assumed_json MATCHES "input_notes"
   OR NOT assumed_json MATCHES "is assumed \\(--sd\\)")
  message(FATAL_ERROR "the sd given with --sd is not said in the report and the JSON")
endif()
if(NOT assumed_report MATCHES "not computed")
  message(FATAL_ERROR "--bootstrap 0 reported intervals it did not compute")
endif()
expect_refused("a candidate listed twice" "'stiffness' is listed twice" ${PROGRAM} diagnose "${WORK_DIR}/case-003/measurements.yaml"
               --simulator analytic --out "${units_dir}/twice2" --candidates stiffness,stiffness --quiet)
# Options checked before anything is simulated: a candidate not in the catalog, an --sd that is
# not one positive number or names no measured observable.
expect_refused("an unknown candidate" "'capilary' is not in this simulator's catalog" ${PROGRAM} diagnose
               "${WORK_DIR}/case-003/measurements.yaml" --simulator analytic --out "${units_dir}/typo" --candidates capilary --quiet)
expect_refused("an sd of 0" "give one sd > 0" ${PROGRAM} diagnose "${units_dir}/no_sd.yaml" --simulator analytic --out "${units_dir}/sd0"
               --sd repose_angle=0 --quiet)
expect_refused("an sd of nothing measured" "--sd repose_angel: no measurement" ${PROGRAM} diagnose "${units_dir}/no_sd.yaml"
               --simulator analytic --out "${units_dir}/sd-typo" --sd repose_angle=0.7 --sd repose_angel=0.7 --quiet)
expect_refused("a twin without measurement noise" "--noise must be > 0"
               ${PROGRAM} twin generate --simulator analytic --cases 1 --noise 0 --out "${units_dir}/no-noise" --quiet)
# A diagnosis suite with a key given twice is refused, naming it; the embedded DEM suite loads
# (its settings are checked with each group's conditions, not alone): with the run store made
# impossible to open (a folder in its place), the diagnosis stops there, past the suite.
file(WRITE "${units_dir}/repeated.yaml" "name: repeated\nsettings:\n  rod-drop: {scale: 0.1, scale: 0.2}\ngroups:\n"
                                        "  - experiment: rod-drop\n    observables: [insertion_depth]\n")
expect_refused("a suite with a repeated key" "repeated.yaml:3:[0-9]+: settings.rod-drop.scale: given twice"
               ${PROGRAM} diagnose "${units_dir}/measured.yaml" --suite "${units_dir}/repeated.yaml" --out "${units_dir}/out2" --quiet)
# A setting on a key a candidate effect sets (the baseline's runs would have the effect), or a
# condition on a calibration parameter (theta overwrites it), is refused, naming it.
file(WRITE "${units_dir}/owned.yaml" "name: owned\nsettings:\n  rod-drop: {scale: 0.1, base_roughness: 0.5}\ngroups:\n"
                                     "  - experiment: rod-drop\n    observables: [insertion_depth]\n")
expect_refused("a suite setting an effect's key" "owned.yaml:3:[0-9]+: settings.rod-drop.base_roughness: 'base_roughness' is set by the base-roughness candidate"
               ${PROGRAM} diagnose "${units_dir}/measured.yaml" --suite "${units_dir}/owned.yaml" --out "${units_dir}/out3" --quiet)
file(WRITE "${units_dir}/theta.yaml" "name: theta\ngroups:\n  - experiment: rod-drop\n    conditions: [{steel_friction: 0.5}]\n"
                                     "    observables: [insertion_depth]\ncalibration:\n  - {parameter: steel_friction, low: 0.3, high: 0.9}\n")
expect_refused("a suite condition on a calibration parameter" "theta.yaml:4:[0-9]+: groups\\[0\\].conditions\\[0\\].steel_friction: 'steel_friction' is a calibration parameter"
               ${PROGRAM} diagnose "${units_dir}/measured.yaml" --suite "${units_dir}/theta.yaml" --out "${units_dir}/out4" --quiet)
file(MAKE_DIRECTORY "${units_dir}/embedded/runs.sqlite")
execute_process(COMMAND ${PROGRAM} diagnose "${units_dir}/measured.yaml" --out "${units_dir}/embedded" --quiet
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(status EQUAL 0 OR err MATCHES "diagnosis_dem_small.yaml" OR NOT err MATCHES "runs.sqlite")
  message(FATAL_ERROR "the embedded DEM suite did not load (status ${status}):\n${out}${err}")
endif()
# --seed-noise scales the stand-in's run-to-run noise: recorded in twin.json with the noise of
# one run, and used again by twin diagnose (the report names the simulator); refused where it
# has no meaning.
set(quiet_dir "${WORK_DIR}-quiet")
file(REMOVE_RECURSE "${quiet_dir}")
# With repeats a case gives the sd of the repeats themselves, as a laboratory does, and the
# diagnosis takes it as holding the truth's seed scatter (no seed noise added); a folder of the
# seventeenth session or before (its twin.json without sd_of_repeats) wrote the instrument's sd
# there, and is read so; generating into it again is refused.
set(repeat_dir "${WORK_DIR}-repeats")
file(REMOVE_RECURSE "${repeat_dir}")
run_step(${PROGRAM} twin generate --simulator analytic --repeats 3 --cases 1 --seed 424242 --out "${repeat_dir}")
run_step(${PROGRAM} twin diagnose "${repeat_dir}" --ablation --bootstrap 0 --no-confirm --quiet)
# The same draw again (as after a kill) leaves the unchanged measurements, and so the diagnosis
# that --resume keeps below, alone.
run_step(${PROGRAM} twin generate --simulator analytic --repeats 3 --cases 1 --seed 424242 --out "${repeat_dir}")
# An ablation of another method revision is removed by a --resume without --ablation (it would
# be scored beside the current diagnosis), the current diagnosis kept.
file(READ "${repeat_dir}/case-001/ablation/diagnosis.json" ablation_json)
string(JSON ablation_json REMOVE "${ablation_json}" method_revision)
file(WRITE "${repeat_dir}/case-001/ablation/diagnosis.json" "${ablation_json}")
file(WRITE "${repeat_dir}/case-001/diagnosis/report.md" "kept by --resume\n")
run_step(${PROGRAM} twin diagnose "${repeat_dir}" --bootstrap 0 --no-confirm --quiet --resume)
file(READ "${repeat_dir}/case-001/diagnosis/report.md" kept)
if(EXISTS "${repeat_dir}/case-001/ablation" OR NOT kept STREQUAL "kept by --resume\n")
  message(FATAL_ERROR "twin diagnose --resume kept an ablation of another method revision, or redid a current diagnosis")
endif()
# A diagnosis made with other options (here another bootstrap) is redone by --resume, and the
# options are in its JSON.
run_step(${PROGRAM} twin diagnose "${repeat_dir}" --bootstrap 1 --no-confirm --quiet --resume)
file(READ "${repeat_dir}/case-001/diagnosis/report.md" redone)
file(READ "${repeat_dir}/case-001/diagnosis/diagnosis.json" redone_json)
string(JSON recorded_bootstrap GET "${redone_json}" settings bootstrap)
if(redone STREQUAL "kept by --resume\n" OR NOT recorded_bootstrap EQUAL 1)
  message(FATAL_ERROR "twin diagnose --resume kept a diagnosis made with other options (bootstrap recorded: ${recorded_bootstrap})")
endif()
file(READ "${repeat_dir}/case-001/diagnosis/diagnosis.json" repeat_diagnosis)
if(NOT repeat_diagnosis MATCHES "\"sd_from_repeats\": true" OR repeat_diagnosis MATCHES "\"sd_from_repeats\": false"
   OR NOT repeat_diagnosis MATCHES "seed noise is not added")
  message(FATAL_ERROR "a twin's sd of its repeats was not taken as holding the seed scatter:\n${repeat_diagnosis}")
endif()
file(READ "${repeat_dir}/twin.json" repeat_setup)
string(JSON older_setup REMOVE "${repeat_setup}" sd_of_repeats)
file(WRITE "${repeat_dir}/twin.json" "${older_setup}")
run_step(${PROGRAM} twin diagnose "${repeat_dir}" --bootstrap 0 --no-confirm --quiet)
file(READ "${repeat_dir}/case-001/diagnosis/diagnosis.json" older_diagnosis)
if(older_diagnosis MATCHES "\"sd_from_repeats\": true" OR NOT older_diagnosis MATCHES "give an instrument's sd")
  message(FATAL_ERROR "an older twin folder's sd was taken as that of the repeats:\n${older_diagnosis}")
endif()
# Measurements newer than their diagnosis but the same (a fresh clone gives every file its
# checkout time) are still the diagnosed ones: scored. Measurements drawn again are not.
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
file(TOUCH "${repeat_dir}/case-001/measurements.yaml")
run_step(${PROGRAM} twin score "${repeat_dir}")
file(APPEND "${repeat_dir}/case-001/measurements.yaml" "# drawn again\n")
expect_refused("scoring a diagnosis of other measurements" "a diagnosis of other measurements"
               ${PROGRAM} twin score "${repeat_dir}")
expect_refused("generating into an older twin folder with repeats" "differs in: sd_of_repeats"
               ${PROGRAM} twin generate --simulator analytic --repeats 3 --cases 1 --seed 424242 --out "${repeat_dir}")
file(REMOVE_RECURSE "${repeat_dir}")
# --candidates limits the effects the hidden truths use (decoys aside); another list is another draw.
set(limited_dir "${WORK_DIR}-limited")
file(REMOVE_RECURSE "${limited_dir}")
run_step(${PROGRAM} twin generate --simulator analytic --cases 6 --seed 424242 --candidates stiffness --out "${limited_dir}")
file(READ "${limited_dir}/sealed/answers.json" limited_answers)
if(limited_answers MATCHES "\"(psd|capillary|rolling-epsd|plasticity|base-roughness)\"" OR NOT limited_answers MATCHES "\"stiffness\"")
  message(FATAL_ERROR "twin generate --candidates stiffness drew other effects:\n${limited_answers}")
endif()
expect_refused("another --candidates into the same folder" "differs in: candidates"
               ${PROGRAM} twin generate --simulator analytic --cases 6 --seed 424242 --out "${limited_dir}")
file(REMOVE_RECURSE "${limited_dir}")
run_step(${PROGRAM} twin generate --simulator analytic --seed-noise 0.5 --cases 1 --seed 424242 --out "${quiet_dir}")
file(READ "${quiet_dir}/twin.json" quiet_setup)
string(JSON recorded GET "${quiet_setup}" seed_noise)
string(JSON run_sd GET "${quiet_setup}" seed_noise_sd "slope-friction/sliding_angle")
if(NOT recorded EQUAL 0.5 OR NOT run_sd EQUAL 0.15)
  message(FATAL_ERROR "twin.json: seed_noise ${recorded}, sliding-angle run sd ${run_sd} (expected 0.5 and 0.15)")
endif()
run_step(${PROGRAM} twin diagnose "${quiet_dir}" --bootstrap 5 --no-confirm --quiet)
file(READ "${quiet_dir}/case-001/diagnosis/diagnosis.json" quiet_diagnosis)
if(NOT quiet_diagnosis MATCHES "seed noise x 0.5")
  message(FATAL_ERROR "twin diagnose did not use the stand-in's recorded seed noise")
endif()
foreach(refused "twin;diagnose;${quiet_dir};--seed-noise;2" "twin;generate;--simulator;analytic;--bootstrap;5;--cases;1;--out;${quiet_dir}-b" "twin;generate;--simulator;dem;--seed-noise;2;--cases;1;--out;${quiet_dir}-dem")
  execute_process(COMMAND ${PROGRAM} ${refused} RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
  if(status EQUAL 0)
    message(FATAL_ERROR "accepted: ${refused}")
  endif()
endforeach()
file(REMOVE_RECURSE "${quiet_dir}")
# Scored with the folder named relative to the working directory, as a user types it.
get_filename_component(parent "${WORK_DIR}" DIRECTORY)
get_filename_component(folder "${WORK_DIR}" NAME)
run_step(${CMAKE_COMMAND} -E chdir "${parent}" ${PROGRAM} twin score "${folder}")
find_program(GNUPLOT gnuplot)
if(GNUPLOT AND NOT EXISTS "${WORK_DIR}/score/confusion.svg")
  message(FATAL_ERROR "twin score in a relative folder drew no confusion matrix")
endif()
foreach(f report.md report.html summary.json cases.csv)
  if(NOT EXISTS "${WORK_DIR}/score/${f}")
    message(FATAL_ERROR "twin score wrote no ${f}")
  endif()
endforeach()
file(READ "${WORK_DIR}/score/summary.json" summary)
string(JSON cases GET "${summary}" cases)
string(JSON top1 GET "${summary}" top1)
string(JSON alarms GET "${summary}" false_alarm)
string(JSON ablation GET "${summary}" ablation_top1)
message("twin suite: ${cases} cases, top-1 ${top1}, false alarms ${alarms}, repose angle alone ${ablation}")
if(NOT cases EQUAL 8)
  message(FATAL_ERROR "expected 8 scored cases, got ${cases}")
endif()
# The issue's targets on the stand-in; the ablation must do worse than the full data.
if(top1 LESS 0.8)
  message(FATAL_ERROR "top-1 accuracy ${top1} below 0.8")
endif()
if(NOT alarms MATCHES "^[0-9.eE+-]+$")  # null: no 'none' case, and the rate below would test nothing
  message(FATAL_ERROR "the suite has no false-alarm rate (${alarms}): it needs 'none' cases")
endif()
if(alarms GREATER 0.1)
  message(FATAL_ERROR "false-alarm rate ${alarms} above 0.1")
endif()
if(NOT ablation LESS top1)
  message(FATAL_ERROR "repose angle alone (${ablation}) did as well as all the data (${top1})")
endif()
