# The physics library: every case, test, benchmark and the scene runner link against it.
set(SALTATION_CORE_SOURCES
  grains.cpp
  neighbour_list.cpp
  pair_tables.cpp
  simulation.cpp
  blow_up.cpp
  thread_count.cpp
  bed.cpp
  random.cpp
  contact/time_step.cpp
  contact/discrete_restitution.cpp
  io/atomic_file.cpp
  io/grain_file.cpp
  io/hdf5.cpp
  io/checkpoint.cpp
  io/provenance.cpp
  io/snapshots.cpp
  io/png.cpp
  io/scene.cpp
  io/scene_size.cpp
  run/interrupt.cpp
  run/output_directory.cpp
  run/progress.cpp
  run/scene_run.cpp
  run/scene_steps.cpp
  run/observers.cpp
  run/granular_profiles.cpp
  run/hops.cpp
  run/midair_collisions.cpp
  run/laser_sheet.cpp
  wind/wind_profile.cpp
  wind/bed_height.cpp
  wind/wind_field.cpp
  wind/flux.cpp
  turbulence/tracer.cpp
  turbulence/turbulence_field.cpp

)
# The physics fingerprint of this build (physics_fingerprint.hpp, cmake/physics_fingerprint.cmake),
# generated into a source of the core: a settled bed records it, every kept run of a case has it
# in its key. Recomputed at every build, rewritten only when it changes.
set(fingerprint_source ${CMAKE_BINARY_DIR}/generated/physics_fingerprint.cpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
add_custom_target(physics_fingerprint
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DOUT=${fingerprint_source}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}"
          -DCXX=${CMAKE_CXX_COMPILER} -DNATIVE=${SALTATION_NATIVE}
          -P ${CMAKE_SOURCE_DIR}/cmake/physics_fingerprint.cmake
  BYPRODUCTS ${fingerprint_source}
  COMMENT "physics fingerprint")
list(APPEND SALTATION_CORE_SOURCES ${fingerprint_source})

add_library(saltation_core ${SALTATION_CORE_SOURCES})
add_dependencies(saltation_core physics_fingerprint)
target_include_directories(saltation_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(saltation_core PUBLIC Eigen3::Eigen GSL::gsl HDF5::HDF5 OpenMP::OpenMP_CXX
                      tomlplusplus::tomlplusplus PNG::PNG)
# GCC 12 reports a false -Wmaybe-uninitialized inside avx512fintrin.h for Eigen (time_step.cpp)
# and for the pair kernel's intrinsics (instantiated in simulation.cpp).
set_source_files_properties(contact/time_step.cpp simulation.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# The same core built without the optional physics (optional_physics.hpp), for the benchmark
# that shows what switching it off at run time costs. Built only by `make bench`.
add_library(saltation_core_bare EXCLUDE_FROM_ALL ${SALTATION_CORE_SOURCES})
target_include_directories(saltation_core_bare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(saltation_core_bare PUBLIC SALTATION_OPTIONAL_PHYSICS=0)
# The same fingerprint: the same sources, and what it compiles out is what the scenes switch off.
add_dependencies(saltation_core_bare physics_fingerprint)
target_link_libraries(saltation_core_bare PUBLIC Eigen3::Eigen GSL::gsl HDF5::HDF5 OpenMP::OpenMP_CXX
                      tomlplusplus::tomlplusplus PNG::PNG)

# The programs' version and commit (app/build_info.hpp), generated at every build into a source of
# its own (cmake/build_info.cmake): a new commit recompiles that file and relinks the programs,
# never the core.
find_package(Git QUIET)
set(build_info_source ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(build_info
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${build_info_source} -DVERSION=${PROJECT_VERSION}
          -DGIT=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${build_info_source}
  COMMENT "build info (version, commit)")
add_library(saltation_build_info STATIC ${build_info_source})
add_dependencies(saltation_build_info build_info)
target_link_libraries(saltation_build_info PUBLIC saltation_core)

# The scene runner, placed at the top of the build tree: build/saltation scene.toml
add_executable(saltation app/saltation.cpp)
target_link_libraries(saltation PRIVATE saltation_core saltation_build_info CLI11::CLI11)
set_target_properties(saltation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `cmake --install`: the core as a CMake package, for find_package(saltation) in a user's program
# (examples/): the target saltation::core, its headers under include/saltation/ in their tree
# (#include <saltation/simulation.hpp>), cmake/saltationConfig.cmake; and the scene runner.
include(GNUInstallDirs)
set_target_properties(saltation_core PROPERTIES EXPORT_NAME core)
target_include_directories(saltation_core INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The headers choose their SIMD width from the instruction set (simd.hpp): a program compiled
# against them must use the core's.
if(SALTATION_NATIVE)
  target_compile_options(saltation_core INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
install(TARGETS saltation_core EXPORT saltation_targets)
install(TARGETS saltation)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/saltation
        FILES_MATCHING PATTERN "*.hpp" PATTERN app EXCLUDE)
install(EXPORT saltation_targets NAMESPACE saltation:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saltation)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/saltationConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saltation)
