// The exit status of every program of the project (the scene runner and the case programs), one
// per kind of outcome, so that a script or a cluster's job system can tell them apart.
#pragma once

namespace saltation::exit_code {
constexpr int ok = 0;
constexpr int check_failed = 1;       // ran, but a check (the regression gate) failed
constexpr int bad_input = 2;          // a scene, a setting or the command line was refused
constexpr int interrupted = 3;        // stopped with a checkpoint (SIGTERM, SIGINT); run again to continue
constexpr int io_failure = 4;         // a file could not be read or written, or is corrupted
constexpr int numerical_failure = 5;  // the run went wrong (non-finite values, overlaps beyond bounds)
constexpr int internal_error = 6;
}  // namespace saltation::exit_code
