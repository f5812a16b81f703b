// The default thread count (core/thread_count.hpp): the rule as a function of what the process
// sees, then the rule read from this process's own affinity mask and environment.
#include <gtest/gtest.h>
#include <sched.h>

#include <cstdlib>

#include "thread_count.hpp"

using saltation::default_thread_count;
using std::nullopt;

TEST(ThreadCount, IsTheAffinityMasksCpusWhenNothingElseIsSet) {
  EXPECT_EQ(default_thread_count(2, nullopt, nullopt), 2);
  EXPECT_EQ(default_thread_count(64, nullopt, nullopt), 64);
}

TEST(ThreadCount, TakesOmpNumThreadsAsARequestEvenAboveTheCpus) {
  EXPECT_EQ(default_thread_count(2, "1", nullopt), 1);
  EXPECT_EQ(default_thread_count(2, "3", nullopt), 3);
  EXPECT_EQ(default_thread_count(8, "4,2", nullopt), 4);  // nested levels: the outermost team's
  EXPECT_EQ(default_thread_count(8, " 2 ", nullopt), 2);
  EXPECT_EQ(default_thread_count(8, "3", "2"), 3);  // the request wins over Slurm's allotment
}

TEST(ThreadCount, TakesSlurmsCpusPerTaskWhenFewerThanTheMasks) {
  EXPECT_EQ(default_thread_count(64, nullopt, "4"), 4);  // a job step not bound to its CPUs
  EXPECT_EQ(default_thread_count(2, nullopt, "8"), 2);   // never more than the process may use
}

TEST(ThreadCount, IgnoresValuesThatAreNoPositiveInteger) {
  for (const char* bad : {"", "0", "-2", "two", "2x", "1.5", ",3", "99999999999"}) {
    SCOPED_TRACE(bad);
    EXPECT_EQ(default_thread_count(6, bad, nullopt), 6);
    EXPECT_EQ(default_thread_count(6, nullopt, bad), 6);
  }
}

TEST(ThreadCount, IsAtLeastOne) { EXPECT_EQ(default_thread_count(0, nullopt, nullopt), 1); }

// The process's own inputs: the environment, and the affinity mask narrowed to one CPU (as
// `taskset -c 0` would). Each test runs in a process of its own (gtest_discover_tests), so the
// changes end with it; they are undone anyway.
TEST(ThreadCount, ReadsThisProcesssEnvironment) {
  ::unsetenv("SLURM_CPUS_PER_TASK");
  ::setenv("OMP_NUM_THREADS", "3", 1);
  EXPECT_EQ(default_thread_count(), 3);
  ::unsetenv("OMP_NUM_THREADS");
  ::setenv("SLURM_CPUS_PER_TASK", "1", 1);
  EXPECT_EQ(default_thread_count(), 1);
  ::unsetenv("SLURM_CPUS_PER_TASK");
}

TEST(ThreadCount, ReadsThisProcesssAffinityMask) {
  ::unsetenv("OMP_NUM_THREADS");
  ::unsetenv("SLURM_CPUS_PER_TASK");
  cpu_set_t all;
  ASSERT_EQ(::sched_getaffinity(0, sizeof all, &all), 0);
  EXPECT_EQ(default_thread_count(), CPU_COUNT(&all));
  int first = 0;
  while (!CPU_ISSET(first, &all)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(::sched_setaffinity(0, sizeof one, &one), 0);
  EXPECT_EQ(default_thread_count(), 1);
  ::sched_setaffinity(0, sizeof all, &all);
}
