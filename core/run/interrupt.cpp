#include "interrupt.hpp"

#include <signal.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace saltation {

namespace {
// A lock-free atomic is the one kind of shared object a signal handler may write (besides a
// volatile sig_atomic_t), and unlike sig_atomic_t the workers' threads may read it safely.
std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  if (requested.exchange(sig) != 0) {  // the second signal: do not wait for the checkpoint
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}
}  // namespace

void stop_on_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write or a read in progress continues rather than failing
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
}

int stop_requested() { return requested.load(std::memory_order_relaxed); }

void request_stop(int signal) { requested.store(signal); }

const char* signal_name(int signal) {
  if (signal == SIGTERM) return "SIGTERM";
  if (signal == SIGINT) return "SIGINT";
  static thread_local char buf[24];
  std::snprintf(buf, sizeof buf, "signal %d", signal);
  return buf;
}

}  // namespace saltation
