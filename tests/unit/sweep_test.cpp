// A case's plan as a unit of work for other runners (cases/common/case_runner.hpp: --list-runs,
// --only-runs, --gather; cases/common/sweep.sh: local processes, a Slurm job array), without a
// Slurm: the listing of a staged plan (stage 1 appears only once stage 0 is kept), runs executed
// one at a time into the run store and gathered to the in-process runner's results.tsv, the
// gather's refusal with the list of what is missing, the local-process runner, the job scripts
// and sbatch lines of --dry-run, and the gather job's report of a task that left its run missing.
// The Slurm itself: tests/cluster/slurm_sweep_test.sh (label cluster).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/program.hpp"
#include "support/temp_dir.hpp"

#ifndef CASE_BINARY
#error "CASE_BINARY (the path of a case program) must be defined by the build"
#endif
#ifndef SWEEP_SCRIPT
#error "SWEEP_SCRIPT (cases/common/sweep.sh) must be defined by the build"
#endif

namespace saltation {
namespace {

namespace fs = std::filesystem;

std::string text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A tiny two-stage plan of the 2D case: a sweep of two theta, then (placed below the jump they
// bracket) one perturbed and one unperturbed run. 0.3 s each, a few seconds of CPU in all.
std::string tiny_plan(const test::TempDir& dir) {
  return "--preset ci --no-figures --bed-store " + (dir / "beds").string() +
         " --param sweep=[0.1,0.2] series=[] grain_check=[] bed_height_check=[] perturbed_of_theta_c=[0.5]"
         " settling_of_theta_c=[] transient_s=0.1 perturbed_duration_s=0.3 --set scene.duration_s=0.3";
}
std::string store(const test::TempDir& dir, const std::string& name) {
  return " --run-store " + (dir / name / "runs").string() + " --out " + (dir / name / "out").string();
}
int run(const std::string& arguments, const fs::path& log) { return test::run_program(CASE_BINARY, arguments, log); }

// The listing's rows (not its comments, nor the plan's messages on stderr): stage, label, status, file.
std::vector<std::vector<std::string>> rows(const std::string& listing) {
  std::vector<std::vector<std::string>> found;
  std::istringstream in(listing);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::istringstream s(line);
    for (std::string f; std::getline(s, f, '\t');) fields.push_back(f);
    if (fields.size() == 4) found.push_back(fields);
  }
  return found;
}

// results.tsv without what differs by nature between two computations of the same runs: the
// runs' wall time and the provenance comments (dates, the runner).
std::string results(const fs::path& out) {
  std::istringstream in(text(out / "results.tsv"));
  std::string kept;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#' && line.rfind("cost_run_seconds\t", 0) != 0) kept += line + "\n";
  return kept;
}

TEST(Sweep, RunsOneAtATimeThenGatheredAreTheInProcessRunnersResults) {
  test::TempDir dir("sweep-pieces");
  const std::string plan = tiny_plan(dir), pieces = plan + store(dir, "pieces");
  ASSERT_EQ(run(plan + store(dir, "whole") + " --workers 2", dir / "whole.log"), 0) << text(dir / "whole.log");
  const std::string whole = results(dir / "whole" / "out");
  ASSERT_NE(whole.find("theta_c\t"), std::string::npos) << whole;

  // An empty store: stage 0's two runs, missing; stage 1 is not planned yet (it needs their results).
  ASSERT_EQ(run(pieces + " --list-runs", dir / "list0.log"), 0) << text(dir / "list0.log");
  auto listed = rows(text(dir / "list0.log"));
  ASSERT_EQ(listed.size(), 2u) << text(dir / "list0.log");
  EXPECT_EQ(listed[0][0], "0");
  EXPECT_EQ(listed[0][1], "sweep_theta0.100_seed1");
  EXPECT_EQ(listed[1][1], "sweep_theta0.200_seed1");
  for (const auto& r : listed) EXPECT_EQ(r[2], "missing");
  EXPECT_TRUE(std::regex_match(listed[0][3], std::regex("[0-9a-f]{16}\\.tsv"))) << listed[0][3];

  // The gather refuses, naming both, and writes no results.
  EXPECT_EQ(run(pieces + " --gather", dir / "gather0.log"), 3) << text(dir / "gather0.log");
  EXPECT_NE(text(dir / "gather0.log").find("missing\tsweep_theta0.100_seed1"), std::string::npos) << text(dir / "gather0.log");
  EXPECT_NE(text(dir / "gather0.log").find("missing\tsweep_theta0.200_seed1"), std::string::npos) << text(dir / "gather0.log");
  EXPECT_FALSE(fs::exists(dir / "pieces" / "out" / "results.tsv"));

  // One run: exactly it is kept, under the file the listing named; the gather now misses the other.
  ASSERT_EQ(run(pieces + " --only-runs sweep_theta0.100_seed1", dir / "one.log"), 0) << text(dir / "one.log");
  EXPECT_TRUE(fs::exists(dir / "pieces" / "runs" / listed[0][3]));
  EXPECT_FALSE(fs::exists(dir / "pieces" / "runs" / listed[1][3]));
  EXPECT_FALSE(fs::exists(dir / "pieces" / "out" / "results.tsv")) << "--only-runs analyses nothing";
  EXPECT_EQ(run(pieces + " --gather", dir / "gather1.log"), 3);
  EXPECT_EQ(text(dir / "gather1.log").find("sweep_theta0.100_seed1"), std::string::npos) << text(dir / "gather1.log");
  EXPECT_NE(text(dir / "gather1.log").find("missing\tsweep_theta0.200_seed1"), std::string::npos) << text(dir / "gather1.log");

  // A label the plan does not have is bad input, named.
  EXPECT_EQ(run(pieces + " --only-runs sweep_theta0.300_seed1", dir / "nosuch.log"), 2);
  EXPECT_NE(text(dir / "nosuch.log").find("no run of the plan is labelled sweep_theta0.300_seed1"), std::string::npos)
      << text(dir / "nosuch.log");

  // Stage 0 complete: stage 1 is planned and listed, below the jump.
  ASSERT_EQ(run(pieces + " --only-runs sweep_theta0.200_seed1", dir / "two.log"), 0) << text(dir / "two.log");
  ASSERT_EQ(run(pieces + " --list-runs", dir / "list1.log"), 0);
  listed = rows(text(dir / "list1.log"));
  ASSERT_EQ(listed.size(), 4u) << text(dir / "list1.log");
  EXPECT_EQ(listed[0][2], "kept");
  EXPECT_EQ(listed[1][2], "kept");
  EXPECT_EQ(listed[2][0], "1");
  EXPECT_EQ(listed[2][2], "missing");
  EXPECT_EQ(listed[2][1].rfind("perturbed_theta", 0), 0u) << listed[2][1];
  EXPECT_EQ(listed[3][1].rfind("unperturbed_theta", 0), 0u) << listed[3][1];

  // Both at once, then the gather: the in-process runner's results, value for value.
  ASSERT_EQ(run(pieces + " --workers 2 --only-runs " + listed[2][1] + "," + listed[3][1], dir / "three.log"), 0)
      << text(dir / "three.log");
  ASSERT_EQ(run(pieces + " --list-runs", dir / "list2.log"), 0);
  EXPECT_NE(text(dir / "list2.log").find("# every run of the plan is kept"), std::string::npos) << text(dir / "list2.log");
  ASSERT_EQ(run(pieces + " --gather", dir / "gather2.log"), 0) << text(dir / "gather2.log");
  EXPECT_EQ(results(dir / "pieces" / "out"), whole);

  // The local-process runner (cases/common/sweep.sh) over its own store: the same results again.
  const std::string processes = std::string("bash ") + SWEEP_SCRIPT + " --runner processes --jobs 2 --program " + CASE_BINARY +
                                " -- " + plan + store(dir, "processes") + " > " + (dir / "processes.log").string() + " 2>&1";
  ASSERT_EQ(std::system(processes.c_str()), 0) << text(dir / "processes.log");
  EXPECT_EQ(results(dir / "processes" / "out"), whole);
  EXPECT_TRUE(fs::exists(dir / "processes" / "out" / "processes" / "logs" / ("stage1_" + listed[3][1] + ".log")));
}

// --dry-run writes the job scripts into <out>/slurm and prints the sbatch lines with the cluster
// options, submitting nothing (an sbatch on the PATH that would record a call is never called);
// the gather job's check, run by hand on a task list whose second task left its run missing,
// names that task, its array job and its log, and exits 3.
TEST(Sweep, SlurmDryRunWritesTheJobScriptsAndTheGatherReportsAMissingTask) {
  test::TempDir dir("sweep-dry-run");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  test::write_text(bin / "sbatch", "#!/bin/sh\ntouch " + (dir / "sbatch_called").string() + "\nexit 1\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const std::string plan = "--preset ci --no-figures --bed-store " + (dir / "beds").string() +
                           " --param sweep=[0.1,0.2,0.3] series=[] grain_check=[] bed_height_check=[]"
                           " perturbed_of_theta_c=[] settling_of_theta_c=[] transient_s=0.1 --set scene.duration_s=0.2" +
                           store(dir, "a");
  const std::string sweep = "PATH=" + bin.string() + ":$PATH bash " + SWEEP_SCRIPT + " --runner slurm --program " + CASE_BINARY;
  const auto shell = [](const std::string& command, const fs::path& log) {
    const int status = std::system((command + " > " + log.string() + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(shell(sweep + " --partition short --account proj7 --time 1:30:00 --runs-per-task 2 --dry-run -- " + plan,
                  dir / "dry.log"),
            0)
      << text(dir / "dry.log");
  EXPECT_FALSE(fs::exists(dir / "sbatch_called")) << "--dry-run submitted";
  const fs::path slurm = fs::canonical(dir / "a" / "out" / "slurm");
  const std::string printed = text(dir / "dry.log");
  EXPECT_NE(printed.find("sbatch --parsable --job-name=jump_metastability_2d.ci.stage0.1 --array=0-1 --cpus-per-task=1 --output=" +
                         (slurm / "logs" / "stage0.1.%a.log").string() +
                         " --partition=short --account=proj7 --time=1:30:00 " + (slurm / "stage0.1.sh").string()),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("sbatch --parsable --dependency=afterany:ARRAY_JOB_ID --job-name=jump_metastability_2d.ci.gather0.1 "
                         "--output=" + (slurm / "logs" / "gather0.1.log").string() +
                         " --partition=short --account=proj7 --time=1:30:00 " + (slurm / "gather0.1.sh").string() +
                         " ARRAY_JOB_ID"),
            std::string::npos)
      << printed;
  // Two runs per task: three runs in two tasks.
  EXPECT_EQ(text(slurm / "stage0.1.tasks"), "sweep_theta0.100_seed1,sweep_theta0.200_seed1\nsweep_theta0.300_seed1\n");
  const std::string array = text(slurm / "stage0.1.sh");
  EXPECT_NE(array.find("#SBATCH --array=0-1\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --partition=short\n#SBATCH --account=proj7\n#SBATCH --time=1:30:00\n"), std::string::npos) << array;
  EXPECT_NE(array.find("--workers 1 --only-runs \"$runs\""), std::string::npos) << array;
  const std::string gather = text(slurm / "gather0.1.sh");
  EXPECT_NE(gather.find("--gather-after 0 1 \"$1\""), std::string::npos) << gather;

  // The gather job's check once the tasks ended: the first task kept its two runs, the second not.
  ASSERT_EQ(run(plan + " --only-runs sweep_theta0.100_seed1,sweep_theta0.200_seed1", dir / "task0.log"), 0)
      << text(dir / "task0.log");
  test::write_text(slurm / "logs" / "stage0.1.1.log", "a task's last words\n");
  ASSERT_EQ(shell(sweep + " --gather-after 0 1 4242 -- " + plan, dir / "gather.log"), 3) << text(dir / "gather.log");
  const std::string report = text(dir / "gather.log");
  EXPECT_NE(report.find("FAILED: task 1 (job 4242_1) of stage 0 did not keep its runs: sweep_theta0.300_seed1 (missing); its log: " +
                        (slurm / "logs" / "stage0.1.1.log").string()),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("    a task's last words"), std::string::npos) << "the log's tail:\n" << report;
  EXPECT_EQ(report.find("FAILED: task 0"), std::string::npos) << report;
  EXPECT_NE(report.find("1 of 2 tasks failed"), std::string::npos) << report;
  EXPECT_FALSE(fs::exists(dir / "sbatch_called")) << "a failed stage submits nothing";

  // Bad runner options are named.
  EXPECT_EQ(shell(sweep + " --runs-per-task 0 -- " + plan, dir / "bad.log"), 2);
  EXPECT_NE(text(dir / "bad.log").find("--runs-per-task '0'"), std::string::npos) << text(dir / "bad.log");
}

}  // namespace
}  // namespace saltation
