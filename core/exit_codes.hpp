// How the programs end: the scene runner (`saltation`) and every case (cases/common/case_runner.cpp)
// return one code per kind of outcome, so that a script or a cluster's job system can tell a scene
// to fix from a disk to check, a run that went wrong, or one to continue with --resume.
#pragma once

#include <filesystem>
#include <ios>
#include <stdexcept>
#include <string>

namespace saltation {

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int check_failed = 1;       // a case's regression gate failed (cases only)
inline constexpr int bad_input = 2;          // the scene, a file it names or the command line: nothing ran
inline constexpr int interrupted = 3;        // stopped with a checkpoint (--stop-after-steps, SIGTERM, SIGINT)
inline constexpr int io_failure = 4;         // a file could not be read or written, or a checkpoint is corrupted
inline constexpr int numerical_failure = 5;  // the run went wrong (blow_up.hpp); the last good checkpoint is kept
inline constexpr int internal_error = 6;     // anything else: out of memory, or a bug
}  // namespace exit_code

// A file that could not be read or written although its name was fine: the disk, not the input.
class IoFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run that went wrong: a grain's state not a finite number, or an overlap beyond the bound.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The exit code of a program that stopped on `e`. Bad input is std::invalid_argument throughout
// the core (require.hpp, the scene schema); the file system's own errors are I/O failures.
inline int exit_code_for(const std::exception& e) {
  if (dynamic_cast<const NumericalFailure*>(&e)) return exit_code::numerical_failure;
  if (dynamic_cast<const IoFailure*>(&e) || dynamic_cast<const std::filesystem::filesystem_error*>(&e) ||
      dynamic_cast<const std::ios_base::failure*>(&e))
    return exit_code::io_failure;
  if (dynamic_cast<const std::invalid_argument*>(&e)) return exit_code::bad_input;
  return exit_code::internal_error;
}

// The codes as `--help` lists them; `check_failed` only for the cases.
inline std::string exit_codes_help(bool with_gate) {
  return std::string("\nExit codes:\n  0  done\n") +
         (with_gate ? "  1  the regression gate failed (the runs are fine: results.tsv missed the reference)\n" : "") +
         "  2  bad input: the scene, a file it names or the command line (the message names the key); nothing ran\n"
         "  3  interrupted: stopped with a checkpoint (--stop-after-steps, SIGTERM, SIGINT); run again to continue\n"
         "  4  I/O failure: a file could not be read or written, or a checkpoint is corrupted\n"
         "  5  numerical failure: a grain's position, velocity or force not finite, or an overlap beyond\n"
         "     [contact] max_overlap_D; the message gives the step, the grains and their neighbours, and the\n"
         "     last good checkpoint is kept\n"
         "  6  internal error: out of memory, or a bug (please report it)\n";
}

}  // namespace saltation
