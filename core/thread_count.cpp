#include "thread_count.hpp"

#include <sched.h>

#include <charconv>
#include <cstdlib>
#include <thread>

namespace saltation {

namespace {

// A positive integer, with the blanks around it that OpenMP's own parser allows; OMP_NUM_THREADS
// may list one count per nesting level ("4,2"): the first is the outermost team's.
std::optional<int> positive_count(std::optional<std::string_view> text) {
  if (!text) return std::nullopt;
  std::string_view t = text->substr(0, text->find(','));
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!t.empty() && blank(t.front())) t.remove_prefix(1);
  while (!t.empty() && blank(t.back())) t.remove_suffix(1);
  int value = 0;
  const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || error != std::errc() || end != t.data() + t.size() || value < 1) return std::nullopt;
  return value;
}

std::optional<std::string_view> environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? std::optional<std::string_view>(value) : std::nullopt;
}

int affinity_cpus() {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  // A machine of more than CPU_SETSIZE (1024) CPUs does not fit the mask: count them all.
  if (sched_getaffinity(0, sizeof mask, &mask) != 0) return static_cast<int>(std::thread::hardware_concurrency());
  return CPU_COUNT(&mask);
}

}  // namespace

int default_thread_count(int affinity_cpus, std::optional<std::string_view> omp_num_threads,
                         std::optional<std::string_view> slurm_cpus_per_task) {
  if (const auto requested = positive_count(omp_num_threads)) return *requested;
  int cpus = affinity_cpus < 1 ? 1 : affinity_cpus;
  if (const auto slurm = positive_count(slurm_cpus_per_task); slurm && *slurm < cpus) cpus = *slurm;
  return cpus;
}

int default_thread_count() {
  return default_thread_count(affinity_cpus(), environment("OMP_NUM_THREADS"), environment("SLURM_CPUS_PER_TASK"));
}

}  // namespace saltation
