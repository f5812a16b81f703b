// How many threads a run takes when nobody says: the CPUs this process may use. A cluster node
// shared with other jobs, or a laptop, gives a process fewer CPUs than the machine has, and a team
// of more threads than its CPUs waits at every barrier for a thread without a core.
#pragma once

#include <optional>
#include <string_view>

namespace saltation {

// The rule, as a function of what the process sees (testable without changing the process):
// - OMP_NUM_THREADS (its first entry, a positive integer) is a request, and is taken as it is;
// - otherwise the CPUs of the affinity mask (sched_getaffinity: taskset, cgroups' cpusets,
//   Slurm's task binding), or fewer when Slurm's SLURM_CPUS_PER_TASK says so (a job step that is
//   not bound to its CPUs sees the whole node in its mask);
// - a value that is not a positive integer is ignored; the result is at least 1.
int default_thread_count(int affinity_cpus, std::optional<std::string_view> omp_num_threads,
                         std::optional<std::string_view> slurm_cpus_per_task);

// The rule applied to this process: its affinity mask and its environment.
int default_thread_count();

}  // namespace saltation
