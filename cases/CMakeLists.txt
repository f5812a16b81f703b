# One directory per thesis result; each builds one driver linked against the core and the
# shared case helpers (reference checks, plots).
add_library(saltation_cases common/checks.cpp)
target_include_directories(saltation_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saltation_cases PUBLIC saltation_core)
target_sources(saltation_cases PRIVATE common/fit.cpp common/saltation_run.cpp common/run_store.cpp)

add_executable(jump_metastability_2d jump_metastability_2d/main.cpp)
target_link_libraries(jump_metastability_2d PRIVATE saltation_cases CLI11::CLI11)
set_target_properties(jump_metastability_2d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
