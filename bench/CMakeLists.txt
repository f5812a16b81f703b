# Benchmark programs (`make bench` builds them into build/bench/). Speed is measured here, never
# in timed unit tests.
add_executable(bench_bed bench_bed.cpp)
target_link_libraries(bench_bed PRIVATE saltation_core CLI11::CLI11)
set_target_properties(bench_bed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(bench_saltation bench_saltation.cpp)
target_link_libraries(bench_saltation PRIVATE saltation_core CLI11::CLI11)
set_target_properties(bench_saltation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# The saltation benchmark on the core built without the optional physics: `make bench` builds it,
# bench/off_costs_nothing.sh runs the two side by side.
add_executable(bench_saltation_bare EXCLUDE_FROM_ALL bench_saltation.cpp)
target_link_libraries(bench_saltation_bare PRIVATE saltation_core_bare CLI11::CLI11)
set_target_properties(bench_saltation_bare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# The pair kernel alone on a frozen bed, for comparing builds of it (bench/README.md).
add_executable(kernel_cost kernel_cost.cpp)
target_link_libraries(kernel_cost PRIVATE saltation_core CLI11::CLI11)
# The false GCC 12 warning inside avx512fintrin.h that core/CMakeLists.txt silences for simulation.cpp.
set_source_files_properties(kernel_cost.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
set_target_properties(kernel_cost PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# The cost of one OpenMP region and one barrier (bench/README.md, "Not there yet").
add_executable(region_cost region_cost.cpp)
target_link_libraries(region_cost PRIVATE OpenMP::OpenMP_CXX)
target_include_directories(region_cost PRIVATE ${PROJECT_SOURCE_DIR}/core)  # threads.hpp, header only
set_target_properties(region_cost PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
