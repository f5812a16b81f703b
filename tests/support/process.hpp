// Running a program as a child process that a test can signal (SIGKILL, SIGTERM) while it runs:
// the kill tests of the scene runner and the case programs.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace saltation::test {

// The program under test: `built` (the path the build defines), or the one an environment
// variable names, so that a test can be run against another build of the program (one from
// before a change, to see the test fail there).
inline std::string program(const char* built, const char* variable) {
  const char* other = std::getenv(variable);
  return other && *other ? other : built;
}

class Child {
 public:
  // Starts `program` with `arguments`, its stdout and stderr into `log`.
  Child(const std::string& program, const std::vector<std::string>& arguments, const std::filesystem::path& log) {
    std::vector<std::string> argv_text = {program};
    argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
      std::vector<char*> argv;
      for (std::string& a : argv_text) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !finished_) kill(pid_, SIGKILL), wait();
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const { ::kill(pid_, sig); }
  // Whether it has ended (without waiting).
  bool finished() {
    if (finished_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) finished_ = true, status_ = status;
    return finished_;
  }
  // Waits for the end: the exit status, or 128 + the signal that ended it.
  int wait() {
    if (!finished_) {
      int status = 0;
      waitpid(pid_, &status, 0);
      finished_ = true, status_ = status;
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }

 private:
  pid_t pid_ = -1;
  bool finished_ = false;
  int status_ = 0;
};

// Polls `condition` every millisecond until it holds (true) or `child` ends or `seconds` pass.
inline bool wait_until(const std::function<bool()>& condition, Child& child, double seconds = 120.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    if (child.finished()) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// Runs `program` with `arguments` to its end: the exit status (128 + signal), its output in `log`
// (as program.hpp's run_program, without a shell: the arguments as they are).
inline int run_child(const std::string& program, const std::vector<std::string>& arguments,
                       const std::filesystem::path& log) {
  Child child(program, arguments, log);
  return child.wait();
}

inline std::string text_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace saltation::test
