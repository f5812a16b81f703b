// Physics a scene can switch on but rarely does: the shear lift, the bed perturbation, the
// turbulence tracer's u_t in the drag. Switched off at run time they must cost nothing: the lift
// and the fluctuating air are template parameters of the drag loop, the perturbation one test
// per step, and a force field that is off (the tracer itself) is not in the scene at all
// (force_field.hpp).
//
// To show that "off" costs nothing, the core can be built without them
// (-DSALTATION_OPTIONAL_PHYSICS=0: bench_saltation_bare, bench/JOURNAL.md): that build has no lift
// variants of the drag loop and no perturbation test, and asking it for either is an error.
#pragma once

#ifndef SALTATION_OPTIONAL_PHYSICS
#define SALTATION_OPTIONAL_PHYSICS 1
#endif

namespace saltation {

inline constexpr bool optional_physics_built = SALTATION_OPTIONAL_PHYSICS != 0;

}  // namespace saltation
