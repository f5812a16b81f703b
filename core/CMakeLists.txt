# The physics library: every case, test, benchmark and the scene runner link against it.
set(SALTATION_CORE_SOURCES
  grains.cpp
  neighbour_list.cpp
  simulation.cpp
  contact/time_step.cpp
  random.cpp
  io/atomic_file.cpp
  io/grain_file.cpp
)
add_library(saltation_core ${SALTATION_CORE_SOURCES})
target_include_directories(saltation_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saltation_core PUBLIC Eigen3::Eigen GSL::gsl HDF5::HDF5 OpenMP::OpenMP_CXX
                      tomlplusplus::tomlplusplus)
