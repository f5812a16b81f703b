# A program of one's own against the installed core:
#   cmake -S examples/grain_drop -B build-example -DCMAKE_PREFIX_PATH=<prefix of cmake --install>
#   cmake --build build-example && build-example/grain_drop
cmake_minimum_required(VERSION 3.20)
project(grain_drop LANGUAGES C CXX)  # C: the HDF5 package the core links against
set(CMAKE_CXX_STANDARD 20)
find_package(saltation REQUIRED)
add_executable(grain_drop main.cpp)
target_link_libraries(grain_drop PRIVATE saltation::core)
