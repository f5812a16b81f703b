// Independent runs of a case shared among the machine's cores: each worker thread takes the next
// run as it becomes free and runs it on one OpenMP thread (two small 2D runs side by side use two
// cores better than one run on two threads). Results are stored by run index, so they do not
// depend on which worker ran what. Progress goes to stderr: a run counts as done when it finished,
// not when it stopped with a checkpoint (a signal, --stop-after-steps) to be continued later.
#pragma once

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace saltation::cases {

// Runs task(k) for k = 0..count-1 on `workers` threads; task returns false when its run stopped
// unfinished. Rethrows the first exception.
inline void run_all(std::size_t count, unsigned workers, const std::function<bool(std::size_t)>& task,
                    const std::string& label) {
  std::atomic<std::size_t> next{0}, done{0}, stopped{0};
  std::mutex error_lock;
  std::exception_ptr error;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    omp_set_num_threads(1);
    for (std::size_t k; (k = next++) < count;) {
      bool finished = false;
      try {
        finished = task(k);
      } catch (...) {
        std::lock_guard<std::mutex> hold(error_lock);
        if (!error) error = std::current_exception();
        next = count;
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!finished) {
        const std::size_t n = ++stopped;
        std::fprintf(stderr, "[%s] %zu/%zu runs done, %zu not finished (stopped with a checkpoint, or not started), %.0f s elapsed\n",
                     label.c_str(), done.load(), count, n, s);
        continue;
      }
      const std::size_t d = ++done;
      std::fprintf(stderr, "[%s] %zu/%zu runs done, %.0f s elapsed, ETA %.0f s\n", label.c_str(), d, count, s,
                   s / static_cast<double>(d) * static_cast<double>(count - d - stopped));
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < std::max(1u, workers); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace saltation::cases
