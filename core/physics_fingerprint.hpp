// The physics fingerprint of this build: a hash of what decides the numbers a run computes (the
// core's and the case runner's sources, the build files, the compiler, its flags and the
// processor; cmake/physics_fingerprint.cmake, generated at build time into a source of the core).
// A settled bed records it (bed.hpp), every kept run of a case has it in its key
// (cases/common/run_store.hpp): what another build computed may differ and is not reused unasked.
#pragma once

#include <string>

namespace saltation {

// 16 hexadecimal digits; the same in every program of one build.
std::string physics_fingerprint();

}  // namespace saltation
