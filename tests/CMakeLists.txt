# Test tiers (ctest labels): unit (physics and behaviour of the core), stability (the extremes),
# refcheck (short reference cases). `make test` runs them all.
find_package(GTest REQUIRED)
include(GoogleTest)

# saltation_test(<name> <label> <sources...>): one gtest executable, its tests registered under <label>.
function(saltation_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE saltation_core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()
