// The shared runner of every case: a case declares what it runs and what it measures, and this
// does the rest (CLI, presets, runs by workers with the run store and resume, costs, results.tsv,
// the thesis check, the regression gate, --write-reference, the figure).
//
// A case is a directory cases/<name>/ with
//   scene.toml    the case's model, a scene file in the scene schema (`saltation --help`);
//   presets.toml  one table per preset (ci, paper, thesis): `set = ["section.key = value", ...]`
//                 overlays the scene, the other keys are the case's own plan parameters, but for
//                 `laser_sheet = ["measure.laser_sheet_<key> = value", ...]`, the runner's: a
//                 laser-sheet camera (core/run/laser_sheet.hpp) on every run that does not enter
//                 its key: the kept run stays the one every case shares, and the camera's
//                 white-pixel series (table `laser_sheet` of the record: t_s, white_pixels) is
//                 kept beside it (<run-store>/<hash>.laser_sheet.tsv, under the key of the scene
//                 with the sheet), through checkpoints too; its PNG frames only with
//                 --laser-sheet-frames (<hash>.frames/). A run kept without the series is run
//                 again to film it (a scene's own [measure] laser_sheet_* films it in its key);
//   main.cpp      the plan (which runs, each a list of settings over the preset's scene) and the
//                 analysis (the values of results.tsv), then `return run_case(the_case, argc, argv)`.
// Its thesis targets and regression references are in reference/<name>/ (targets.tsv,
// <preset>.tsv), its figure script is plots/<name>.gp, and everything it writes goes to
// build/cases/<name>/<preset>/.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "run/run_record.hpp"

namespace saltation::cases {

// One run of a case's plan.
struct PlannedRun {
  std::string label;                   // unique; the file name of the kept run (runs/<label>.tsv)
  std::string kind;                    // what the analysis does with it (sweep, settling, ...)
  std::map<std::string, double> tags;  // theta, seed, ... as the analysis reads them
  std::vector<std::string> settings;   // section.key=value over the preset's scene
  std::string scene_from;              // another case whose scene and preset this run starts from
                                       // (so that its runs are shared); empty: this case's
  RunRecord record;                    // what it measured, filled by the runner

  double tag(const std::string& name) const;
  bool stopped() const { return record.scalar("stopped") != 0.0; }
};

// What the plan and the analysis can read: the preset's parameters and the resolved scene.
class CaseContext {
 public:
  std::string case_name, preset;
  std::filesystem::path out;
  toml::table parameters;  // the preset's table of presets.toml, without `set`
  Scene scene;             // the case's scene with the preset's and the command line's settings

  std::string scene_text;  // the scene as text, settings applied (what the runs start from)

  double number(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;  // an array, or [] when absent
  const Material& material() const { return scene.material; }
  // Another case under the same preset and command-line settings (not its --param): its scene and
  // its plan's parameters, for runs that share its settings (PlannedRun::scene_from).
  const CaseContext& of(const std::string& other_case) const;

  std::function<const CaseContext&(const std::string&)> other_cases;  // set by the runner
};

struct Case {
  std::string name;     // the directory, program, make target, test and output folder
  std::string summary;  // one line for --help
  // The runs of stage 0, 1, ...: each stage may place its runs by the results of the ones
  // before it (the 2D case puts its metastable runs below the jump its sweep found). An empty
  // list ends the plan.
  std::function<std::vector<PlannedRun>(const CaseContext&, const std::vector<PlannedRun>& done, int stage)> plan;
  // The values of results.tsv from every run (the runner adds the costs); tables and series go
  // to files in ctx.out.
  std::function<std::map<std::string, double>(const CaseContext&, const std::vector<PlannedRun>& runs)> analyse;
  // A case that compares others (rescaling_2d_3d) may have no scene.toml of its own: it then
  // starts from this case's scene and preset settings. Empty: cases/<name>/scene.toml.
  std::string scene_from = {};
};

// The preset's laser sheet (its `laser_sheet` settings over the case's scene, resolved as a run's
// would be: defaults, the frame's window); off (interval_s = 0) when the preset films nothing.
MeasureSetup::LaserSheet preset_laser_sheet(const CaseContext& c);

// The case's program: parses the command line (--help lists it and the exit codes) and returns
// the exit status of exit_codes.hpp: 0 when every run ran and the regression gate passed, 1 when
// the gate failed, 2 on bad input, 3 when runs were interrupted with a checkpoint
// (--stop-after-steps, SIGTERM, SIGINT) and the case did not finish, 4 on an I/O failure (a
// corrupted checkpoint too), 5 when a run went wrong
// (blow_up.hpp; its checkpoint is kept), 6 otherwise.
int run_case(const Case& c, int argc, char** argv);

}  // namespace saltation::cases
