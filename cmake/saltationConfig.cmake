# find_package(saltation): the target saltation::core, the DEM core library with its headers
# (#include <saltation/...>), and the libraries it links against (the same find_package calls as
# the project's CMakeLists.txt). HDF5's C interface needs the C language: project(... C CXX).
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(GSL)
find_dependency(HDF5 COMPONENTS C)
find_dependency(OpenMP COMPONENTS CXX)
find_dependency(tomlplusplus)
find_dependency(PNG)
include(${CMAKE_CURRENT_LIST_DIR}/saltation_targets.cmake)
