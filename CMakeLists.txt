cmake_minimum_required(VERSION 3.20)
project(saltation VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SALTATION_NATIVE "Optimise for this machine's instruction set (-march=native)" ON)
option(SALTATION_TESTS "Build the tests" ON)
option(SALTATION_BENCH "Build the benchmarks" ON)
option(SALTATION_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (make test-sanitize)" OFF)

# -fno-math-errno: sqrt sets no errno, so the pair kernel can use SIMD square roots (still IEEE).
add_compile_options(-fno-math-errno)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SALTATION_NATIVE)
  add_compile_options(-march=native)
  # GCC's vectoriser then reads the lanes of an indexed load (the wind profile at each grain's
  # height) one by one instead of with a gather instruction: on this project's Zen 5 VM the
  # gathers made the wind's drag pass 1.33x slower (bench/JOURNAL.md). The pair kernel's own
  # gathers are intrinsics, which this does not touch.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-mtune-ctrl=^use_gather)
  endif()
endif()
# Release: -O3, and no -ffast-math: results must be reproducible and IEEE.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(SALTATION_SANITIZE)
  # Memory errors (out of bounds, use after free, leaks) and undefined behaviour, each one stopping
  # the test at its first report with a stack. GCC leaves float-cast-overflow out of `undefined`:
  # a double too large for the integer it is cast to (a count from a huge scene value) is
  # undefined too, so it is asked for by name.
  set(saltation_sanitizers -fsanitize=address,undefined,float-cast-overflow)
  add_compile_options(${saltation_sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(${saltation_sanitizers})
  # With the instrumentation GCC 12 sees values "used uninitialized" inside library headers
  # (Eigen's AVX-512 transposes, std::regex's automaton); the Release build keeps these warnings.
  add_compile_options(-Wno-uninitialized -Wno-maybe-uninitialized)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PNG REQUIRED)  # the laser sheet's frames (core/io/png.hpp)

if(SALTATION_TESTS)
  enable_testing()  # before cases/: each case registers its refcheck test
endif()
add_subdirectory(core)
add_subdirectory(tools/video)
add_subdirectory(cases)
if(SALTATION_BENCH)
  add_subdirectory(bench)
endif()
if(SALTATION_TESTS)
  add_subdirectory(tests)
endif()
