# One directory per thesis result (case_runner.hpp): cases/<name>/main.cpp, scene.toml,
# presets.toml, README.md; reference/<name>/; plots/<name>.gp. The shared runner and analysis
# helpers are the library saltation_cases.
add_library(saltation_cases common/checks.cpp common/fit.cpp common/run_store.cpp common/case_runner.cpp
            common/bursts.cpp common/heavy_tail_fits.cpp common/instrument_bursts.cpp common/flux_bursts.cpp
            common/regime_map.cpp)
target_include_directories(saltation_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saltation_cases PUBLIC saltation_core saltation_video saltation_build_info CLI11::CLI11)
# The runner finds a case's scene, presets, references and plot script from the project's root.
target_compile_definitions(saltation_cases PRIVATE SALTATION_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# saltation_case(<name> [AFTER case...]): the case's program build/bin/<name> and its refcheck test
# <name>.ci (the ci preset, gated by reference/<name>/ci.tsv, its figures drawn as `make <name>` draws
# them: a plot script that fails fails the test).
# The test runs every run afresh, except for a case that compares others (AFTER): it runs after
# their tests and reuses the runs they have just computed (the run store), as a user's would.
function(saltation_case name)
  cmake_parse_arguments(CASE "" "" "AFTER" ${ARGN})
  add_executable(${name} ${name}/main.cpp)
  target_link_libraries(${name} PRIVATE saltation_cases)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  if(SALTATION_TESTS)
    set(fresh --fresh)
    set(after)
    if(CASE_AFTER)
      set(fresh)
      list(TRANSFORM CASE_AFTER APPEND .ci OUTPUT_VARIABLE after)
    endif()
    add_test(NAME ${name}.ci
             COMMAND ${name} --preset ci --out ${CMAKE_BINARY_DIR}/cases/${name}/ci --bed-store ${CMAKE_BINARY_DIR}/beds
                     --run-store ${CMAKE_BINARY_DIR}/runs ${fresh}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(${name}.ci PROPERTIES LABELS refcheck TIMEOUT 1800 DEPENDS "${after}")
  endif()
endfunction()

saltation_case(jump_metastability_2d)
saltation_case(owen_fit_3d)
saltation_case(rescaling_2d_3d AFTER owen_fit_3d jump_metastability_2d)
saltation_case(midair_restitution_peak)
saltation_case(intermittent_bursts)

# The burst detector and the tail fits on any series `t q` (standard input): build/bin/burst_statistics.
add_executable(burst_statistics common/burst_statistics.cpp)
target_link_libraries(burst_statistics PRIVATE saltation_cases)
set_target_properties(burst_statistics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
