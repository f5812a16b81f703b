# One directory per thesis result; each builds one driver linked against the core and the
# shared case helpers (reference checks, plots).
add_library(saltation_cases common/checks.cpp)
target_include_directories(saltation_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saltation_cases PUBLIC saltation_core)
