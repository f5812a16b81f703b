// Running one of the project's programs as a user does: its exit code, its output in a file.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace saltation::test {

// `program arguments`, stdout and stderr to `log`; the exit code, or -1 when it did not exit.
inline int run_program(const std::string& program, const std::string& arguments, const std::filesystem::path& log) {
  const std::string command = program + " " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

#ifdef SALTATION_BINARY
// The scene runner, whose path the build gives the tests that run it (tests/CMakeLists.txt).
inline int run_saltation(const std::string& arguments, const std::filesystem::path& log) {
  return run_program(SALTATION_BINARY, arguments, log);
}
#endif

}  // namespace saltation::test
