# Test tiers (ctest labels): unit (physics and behaviour of the core), stability (the extremes),
# refcheck (short reference cases), report (the report page), install (the installed package),
# cluster (a sweep through a single-node Slurm).
# `make test` runs them all.
find_package(GTest REQUIRED)
include(GoogleTest)

# saltation_test(<name> <label> <sources...>): one gtest executable, its tests registered under <label>.
# Tests run on one OpenMP thread each: ctest runs them in parallel, and the core's results do not
# depend on the thread count (threads.hpp), so more threads per test would only oversubscribe.
function(saltation_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE saltation_core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endfunction()

saltation_test(contact_test unit unit/contact_test.cpp)
saltation_test(conservation_test unit unit/conservation_test.cpp)
saltation_test(neighbour_list_test unit unit/neighbour_list_test.cpp)
saltation_test(pair_kernel_test unit unit/pair_kernel_test.cpp)
saltation_test(restitution_classes_test unit unit/restitution_classes_test.cpp)
saltation_test(chapter7_observers_test unit unit/chapter7_observers_test.cpp)
# Every observer of a windy run under fused steps measures what the step-by-step run measures.
saltation_test(fused_observers_test unit unit/fused_observers_test.cpp)
# The laser sheet's frames (core/run/laser_sheet.hpp) and the tunnel's video pipeline on them
# (tools/video/), with the command build/bin/video_bursts.
saltation_test(laser_sheet_test unit unit/laser_sheet_test.cpp)
saltation_test(video_bursts_test unit unit/video_bursts_test.cpp)
target_link_libraries(video_bursts_test PRIVATE saltation_video)
target_compile_definitions(video_bursts_test PRIVATE VIDEO_BURSTS_BINARY="$<TARGET_FILE:video_bursts>")
add_dependencies(video_bursts_test video_bursts)
saltation_test(gravity_wall_test unit unit/gravity_wall_test.cpp)
saltation_test(grain_columns_test unit unit/grain_columns_test.cpp)
saltation_test(bed_test unit unit/bed_test.cpp)
saltation_test(case_runner_test unit unit/case_runner_test.cpp)
target_compile_definitions(case_runner_test PRIVATE CASE_BINARY="$<TARGET_FILE:jump_metastability_2d>"
                           SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(case_runner_test jump_metastability_2d)
target_link_libraries(case_runner_test PRIVATE saltation_video)  # the laser sheet's frames through the tunnel's pipeline
# A case's plan for other runners: --list-runs, --only-runs, --gather, cases/common/sweep.sh's local
# processes and its Slurm job scripts (--dry-run) and gather check, without a Slurm.
saltation_test(sweep_test unit unit/sweep_test.cpp)
target_compile_definitions(sweep_test PRIVATE CASE_BINARY="$<TARGET_FILE:jump_metastability_2d>"
                           SWEEP_SCRIPT="${CMAKE_SOURCE_DIR}/cases/common/sweep.sh")
add_dependencies(sweep_test jump_metastability_2d)
saltation_test(scene_test unit unit/scene_test.cpp)
target_compile_definitions(scene_test PRIVATE SALTATION_BINARY="$<TARGET_FILE:saltation>")
add_dependencies(scene_test saltation)
saltation_test(run_test unit unit/run_test.cpp)
# The scene runner and a case program as child processes: reused directories, resumes, corrupted
# checkpoints, provenance; SIGKILL, SIGTERM and SIGINT mid-run. SALTATION_TEST_BINARY and
# SALTATION_TEST_CASE_BINARY, when set, name other builds of them to test (one from before a change).
saltation_test(snapshots_test unit unit/snapshots_test.cpp)
saltation_test(outputs_test unit unit/outputs_test.cpp)
target_compile_definitions(outputs_test PRIVATE SALTATION_BINARY="$<TARGET_FILE:saltation>")
add_dependencies(outputs_test saltation)
saltation_test(kill_test unit unit/kill_test.cpp)
target_compile_definitions(kill_test PRIVATE SALTATION_BINARY="$<TARGET_FILE:saltation>"
                           CASE_BINARY="$<TARGET_FILE:jump_metastability_2d>")
add_dependencies(kill_test saltation jump_metastability_2d)
# Bad input to the `saltation` program: a table of mistakes, each with its exit code and message.
saltation_test(bad_input_test unit unit/bad_input_test.cpp)
target_compile_definitions(bad_input_test PRIVATE SALTATION_BINARY="$<TARGET_FILE:saltation>")
add_dependencies(bad_input_test saltation)
# The default thread count: the CPUs the process may use (core/thread_count.hpp).
saltation_test(thread_count_test unit unit/thread_count_test.cpp)
# The steps' barrier: nobody passes early, in any of its phases.
saltation_test(backoff_barrier_test unit unit/backoff_barrier_test.cpp)
# The team a run takes: the faster of all threads and one.
saltation_test(team_size_test unit unit/team_size_test.cpp)

# The turbulence tracer's statistics, random streams, resume, convergence in dt, extreme <eps>.
saltation_test(turbulence_test unit unit/turbulence_test.cpp)

saltation_test(extremes_test stability stability/extremes_test.cpp)
# A run that goes wrong stops (core/blow_up.hpp): in the core and as the runner's exit code.
saltation_test(blow_up_test stability stability/blow_up_test.cpp)
target_compile_definitions(blow_up_test PRIVATE SALTATION_BINARY="$<TARGET_FILE:saltation>")
add_dependencies(blow_up_test saltation)

# The wind (core/wind/): drag, feedback, bed height, checkpoints; the flux measurements.
saltation_test(wind_test unit unit/wind_test.cpp)
saltation_test(wind_start_test unit unit/wind_start_test.cpp)
# The drag pass's logarithm (core/simd_log.hpp) against the logarithm in extended precision.
saltation_test(simd_log_test unit unit/simd_log_test.cpp)
# The integer-double conversions that keep the per-grain loops in SIMD lanes on AVX2, against the casts.
saltation_test(exact_conversions_test unit unit/exact_conversions_test.cpp)
saltation_test(flux_test unit unit/flux_test.cpp)
# The wind's vertical grid ([wind] grid_D): exactness, the bed height and convergence as the spacing shrinks.
saltation_test(wind_grid_test unit unit/wind_grid_test.cpp)

# The scene parser under seeded random mutations of the repository's scenes (tests/fuzz/): a fixed
# number of them here, a few seconds; `build/tests/scene_fuzz --seconds 600` for a longer search.
add_executable(scene_fuzz fuzz/scene_fuzz.cpp)
target_link_libraries(scene_fuzz PRIVATE saltation_core CLI11::CLI11)
target_compile_definitions(scene_fuzz PRIVATE SALTATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME scene_fuzz COMMAND scene_fuzz --mutations 20000 --seed 1)
set_tests_properties(scene_fuzz PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# The case helpers (unit tests against the library saltation_cases): the reference checker can
# fail; the fits recover known parameters.
function(saltation_case_test name)
  saltation_test(${name} unit ${ARGN})
  target_link_libraries(${name} PRIVATE saltation_cases)
endfunction()
saltation_case_test(checks_test unit/checks_test.cpp)
saltation_case_test(fit_test unit/fit_test.cpp)
saltation_case_test(chapter7_tables_test unit/chapter7_tables_test.cpp)
saltation_case_test(run_store_test unit/run_store_test.cpp)
# The burst detector on a series with known bursts; the tail fits recover seeded laws.
saltation_case_test(bursts_test unit/bursts_test.cpp)
# The tunnel's instrument on a run's laser-sheet series beside the flux detector
saltation_case_test(instrument_bursts_test unit/instrument_bursts_test.cpp)
saltation_case_test(heavy_tail_fits_test unit/heavy_tail_fits_test.cpp)

# Reference cases, short presets (label refcheck): registered with each case (cases/CMakeLists.txt,
# saltation_case), since SALTATION_TESTS is on.

# The report page (tools/report.py) built from the committed results and loaded in headless
# Chromium (label report): every figure loads, every case and committed result set appears; and
# a figure overwritten with garbage is the one failure the page's check finds.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME report.figures_and_cases
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/report_test.py --root ${CMAKE_SOURCE_DIR}
                 --out ${CMAKE_BINARY_DIR}/report_test/page)
add_test(NAME report.broken_figure_found
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/report_test.py --root ${CMAKE_SOURCE_DIR}
                 --out ${CMAKE_BINARY_DIR}/report_test/broken --break-one-figure)
set_tests_properties(report.figures_and_cases report.broken_figure_found PROPERTIES LABELS report TIMEOUT 300)

# A sweep through a real Slurm (label cluster): a single-node cluster of its own started by hand
# from the Debian packages (installed when missing), a tiny two-stage sweep of the 2D case by
# cases/common/sweep.sh, one task killed, the resubmission, the in-process runner's results; the
# daemons stopped by their PIDs. Needs root (skipped otherwise); alone, since its jobs take both CPUs.
add_test(NAME cluster.slurm_sweep_killed_task_resubmitted
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_sweep_test.sh $<TARGET_FILE:jump_metastability_2d>
                 ${CMAKE_SOURCE_DIR}/cases/common/sweep.sh ${CMAKE_BINARY_DIR}/cluster_test
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cluster.slurm_sweep_killed_task_resubmitted PROPERTIES LABELS cluster TIMEOUT 600 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE ENVIRONMENT OMP_NUM_THREADS=1)

# The core as a package (label install): `cmake --install` into a scratch prefix, then
# examples/grain_drop configured, built against it alone and run.
add_test(NAME install.example_builds_against_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/install_test)
set_tests_properties(install.example_builds_against_package PROPERTIES LABELS install TIMEOUT 600)

# Every case's run keys against the committed lists (reference/<case>/run_keys/): a change to an
# existing scene's canonical text would orphan the committed results' runs in the store.
add_test(NAME run_keys COMMAND bash ${CMAKE_SOURCE_DIR}/tests/run_keys/run_keys.sh ${CMAKE_BINARY_DIR})
set_tests_properties(run_keys PROPERTIES LABELS unit)
# intermittent_bursts' plan: a grid's series length, a point in two grids as the longer series.
add_test(NAME intermittent_bursts.plan
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cases/bursts_plan_test.sh $<TARGET_FILE:intermittent_bursts>)
set_tests_properties(intermittent_bursts.plan PROPERTIES LABELS unit)
# intermittent_bursts' analysis and figures on archived paper runs, one of them without any flux.
add_test(NAME intermittent_bursts.figures
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cases/bursts_figures_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(intermittent_bursts.figures PROPERTIES LABELS unit)
# A case's speed-accuracy trade with settings side by side (cases/common/trade.sh), on a stand-in program.
add_test(NAME trade.parallel_settings COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cases/trade_parallel_test.sh)
set_tests_properties(trade.parallel_settings PROPERTIES LABELS unit TIMEOUT 120)
# A preset's kept runs archived beside its results and restored into a store (a tiny 2D plan, run).
add_test(NAME case_runner.archive_runs
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cases/archive_runs_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(case_runner.archive_runs PROPERTIES LABELS unit)
