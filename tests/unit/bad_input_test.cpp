// Bad input to the scene runner, as a user meets it: the `saltation` program on a scene file with
// one mistake. Every row asserts the exit code (exit_codes.hpp: 2 bad input, 4 an I/O failure),
// that the message names the key the user wrote (and its value where it has one), and that no
// file is left under a final name: a refused run writes nothing but, at most, a partial file.
// Every key's wrong type, a value out of range, NaN and inf; sizes that would overflow or never
// finish (issue #17); and the file-system cases.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "exit_codes.hpp"
#include "io/scene.hpp"
#include "support/files.hpp"
#include "support/program.hpp"
#include "support/temp_dir.hpp"

namespace saltation {
namespace {

namespace fs = std::filesystem;

// A small valid scene (it runs in a fraction of a second); each row changes one thing in it. Its
// bed is one [[grain]]; or, with `bed` given, that [bed] section and no [[grain]].
std::string base_scene(const fs::path& dir, const std::string& grain = "x = 5.0\ny = 2.0\n", const std::string& bed = "") {
  return "[scene]\ndimension = 2\nseed = 1\nduration_s = 0.001\n[domain]\nlength_D = 10\nheight_D = 20\n"
         "[contact]\ntau_c = 0.05\nrestitution = 0.7\n[bed]\n" + (bed.empty() ? "source = \"grains\"\n" : bed) +
         "[output]\ndirectory = \"" + (dir / "out").string() + "\"\nprogress = false\n" +
         (bed.empty() ? "[[grain]]\n" + grain : "");
}

// Writes what a row needs into its directory and returns the command line's arguments.
using Arguments = std::function<std::string(const fs::path& dir)>;

// The base scene with `section.key=value` settings over it (TOML values: nan, inf, "text"), on
// its grain or, with `bed`, on that [bed] section.
Arguments set(std::vector<std::string> settings, const std::string& bed = "") {
  return [settings, bed](const fs::path& dir) {
    test::write_text(dir / "scene.toml", with_settings(base_scene(dir, "x = 5.0\ny = 2.0\n", bed), "scene.toml", settings));
    return (dir / "scene.toml").string();
  };
}

// A generated bed of `grains` grains, kept in the row's directory.
Arguments generated(const std::string& grains, std::vector<std::string> settings) {
  return [grains, settings](const fs::path& dir) {
    return set(settings, "source = \"generate\"\ngrains = " + grains + "\nstore = \"" + (dir / "beds").string() + "\"\n")(dir);
  };
}

// The base scene with its grain written as given.
Arguments grain(const std::string& lines) {
  return [lines](const fs::path& dir) {
    test::write_text(dir / "scene.toml", base_scene(dir, lines));
    return (dir / "scene.toml").string();
  };
}

// The base scene on the grain file `name` with this content (none: no such file, or with the
// name bed.d, a directory).
Arguments grain_file(const std::string& content, const std::string& name = "bed.txt") {
  return [content, name](const fs::path& dir) {
    if (!content.empty()) test::write_text(dir / name, content);
    if (name == "bed.d") fs::create_directory(dir / name);
    test::write_text(dir / "scene.toml", base_scene(dir, "", "source = \"file\"\nfile = \"" + (dir / name).string() + "\"\n"));
    return (dir / "scene.toml").string();
  };
}

// The base scene writing to `blocker/<below>`, where blocker is a regular file.
Arguments output_at_a_file(const std::string& below) {
  return [below](const fs::path& dir) {
    test::write_text(dir / "blocker", "a file\n");
    return set({"output.directory=" + (below.empty() ? dir / "blocker" : dir / "blocker" / below).string()})(dir);
  };
}

const std::string header = "# box: 0 10 xlo xhi ; 0 20 ylo yhi ; -0.5 0.5 zlo zhi\n";

struct Row {
  std::string what;
  Arguments arguments;
  int code;
  std::vector<std::string> named;  // what the message must contain: the key, its value
};

// Every regular file under `dir`, relative to it.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> found;
  for (const auto& f : fs::recursive_directory_iterator(dir))
    if (f.is_regular_file()) found.insert(fs::relative(f.path(), dir).string());
  return found;
}

const int bad = exit_code::bad_input, io = exit_code::io_failure;

TEST(BadInput, EachIsRefusedWithItsExitCodeAMessageNamingItAndNoFileWritten) {
  const std::vector<Row> rows = {
      // [scene]
      {"duration as a string", set({"scene.duration_s=\"1\""}), bad, {"[scene] duration_s", "must be a number"}},
      {"duration NaN", set({"scene.duration_s=nan"}), bad, {"[scene] duration_s", "nan", "not a finite number"}},
      {"duration inf", set({"scene.duration_s=inf"}), bad, {"[scene] duration_s", "inf"}},
      {"duration negative", set({"scene.duration_s=-1"}), bad, {"[scene] duration_s", "-1", "out of range"}},
      {"duration 1e300: never finishes", set({"scene.duration_s=1e300"}), bad, {"duration_s = 1e+300", "steps", "limit of 1e+12"}},
      {"dimension a fraction", set({"scene.dimension=2.5"}), bad, {"[scene] dimension", "must be an integer"}},
      {"dimension 4", set({"scene.dimension=4"}), bad, {"[scene] dimension", "4", "2 to 3"}},
      {"seed negative", set({"scene.seed=-1"}), bad, {"[scene] seed", "-1"}},
      {"seed a word", set({"scene.seed=one"}), bad, {"[scene] seed", "must be an integer"}},
      // [domain]
      {"length 0", set({"domain.length_D=0"}), bad, {"[domain] length_D", "value 0", "> 0"}},
      {"length 1e300: no integer overflow", set({"domain.length_D=1e300"}), bad, {"length_D = 1e+300", "cells", "limit"}},
      {"length NaN", set({"domain.length_D=nan"}), bad, {"[domain] length_D", "nan"}},
      {"height inf", set({"domain.height_D=inf"}), bad, {"[domain] height_D", "inf"}},
      {"width negative", set({"domain.width_D=-3"}), bad, {"[domain] width_D", "-3"}},
      // [material]
      {"diameter 0", set({"material.diameter_mean_m=0"}), bad, {"[material] diameter_mean_m", "value 0"}},
      {"sigma 0.5", set({"material.diameter_sigma_rel=0.5"}), bad, {"[material] diameter_sigma_rel", "0.5", "0 to 0.3"}},
      {"grain density 1e-300: named, not gravity", set({"material.grain_density=1e-300"}), bad,
       {"[material] grain_density", "1e-300", "air_density"}},
      {"grain density NaN", set({"material.grain_density=nan"}), bad, {"[material] grain_density", "nan"}},
      {"air density negative", set({"material.air_density=-1"}), bad, {"[material] air_density", "-1", ">= 0"}},
      {"air viscosity 0", set({"material.air_viscosity=0"}), bad, {"[material] air_viscosity", "value 0"}},
      {"gravity inf", set({"material.gravity=inf"}), bad, {"[material] gravity", "inf"}},
      {"grain mass unknown", set({"material.grain_mass=cube"}), bad, {"[material] grain_mass", "\"cube\""}},
      {"gravity_on a number", set({"material.gravity_on=1"}), bad, {"[material] gravity_on", "true or false"}},
      {"buoyancy a string", set({"material.buoyancy=\"yes\""}), bad, {"[material] buoyancy", "true or false"}},
      // [contact]
      {"tau_c 1e-300: never finishes", set({"contact.tau_c=1e-300"}), bad, {"tau_c = 1e-300", "steps", "limit of 1e+12"}},
      {"tau_c NaN", set({"contact.tau_c=nan"}), bad, {"[contact] tau_c", "nan"}},
      {"tau_c a string", set({"contact.tau_c=\"0.05\""}), bad, {"[contact] tau_c", "must be a number"}},
      {"steps per contact 1e300", set({"contact.steps_per_contact=1e300"}), bad,
       {"[contact] steps_per_contact", "1e+300", "at most 1e5"}},
      {"steps per contact too coarse", set({"contact.restitution=0.01", "contact.steps_per_contact=3"}), bad,
       {"steps_per_contact = 3", "too coarse"}},
      {"restitution 1.5", set({"contact.restitution=1.5"}), bad, {"[contact] restitution", "1.5", "0 < e <= 1"}},
      {"restitution NaN", set({"contact.restitution=nan"}), bad, {"[contact] restitution", "nan"}},
      {"mid-air restitution 0", set({"contact.restitution_midair=0"}), bad, {"[contact] restitution_midair", "value 0"}},
      {"wall restitution inf", set({"contact.restitution_wall=inf"}), bad, {"[contact] restitution_wall", "inf"}},
      {"skin 5", set({"contact.neighbour_skin_D=5"}), bad, {"[contact] neighbour_skin_D", "5", "0.001 to 1"}},
      {"overlap bound 0", set({"contact.max_overlap_D=0"}), bad, {"[contact] max_overlap_D", "value 0", "> 0"}},
      {"overlap bound NaN", set({"contact.max_overlap_D=nan"}), bad, {"[contact] max_overlap_D", "nan"}},
      {"mid-air collisions a number", set({"contact.midair_collisions=0"}), bad, {"[contact] midair_collisions", "true or false"}},
      {"tangential dashpot a string", set({"contact.tangential_dashpot=\"true\""}), bad, {"[contact] tangential_dashpot"}},
      {"calibrated restitution 2", set({"contact.calibrated_restitution=2"}), bad, {"[contact] calibrated_restitution"}},
      {"wall damping a float", set({"contact.wall_tangential_damping=1.0"}), bad, {"[contact] wall_tangential_damping"}},
      // [bed]
      {"bed source unknown", set({"bed.source=sandpit"}), bad, {"[bed] source", "\"sandpit\""}},
      {"a bed of 1e8 grains: no bare bad_alloc", generated("100000000", {}), bad,
       {"[bed] grains", "100000000", "GiB", "of this machine"}},
      {"bed grains 1e9", generated("1000000000", {}), bad, {"[bed] grains", "1 to 100000000"}},
      {"layers 1e5", generated("10", {"bed.layers=1e5"}), bad, {"[bed] layers", "0.01 to 10000"}},
      {"layers on a box 1e300 long", generated("10", {"domain.length_D=1e300", "bed.layers=12"}), bad,
       {"[bed] layers", "e+301 grains", "4294967295"}},
      {"settling a bed at tau_c 1e-8: never finishes", generated("10", {"contact.tau_c=1e-8", "scene.duration_s=1e-8"}), bad,
       {"tau_c = 1e-08", "settling the bed", "limit of 1e+12"}},
      {"settling energy 0", generated("10", {"bed.settle_kinetic_energy=0"}), bad, {"[bed] settle_kinetic_energy", "1e-12 to 1"}},
      {"zero velocities a string", set({"bed.zero_velocities=\"no\""}), bad, {"[bed] zero_velocities"}},
      {"bed seed a fraction", set({"bed.seed=1.5"}), bad, {"[bed] seed", "integer"}},
      // [trigger], [perturbation]
      {"trigger grains negative", set({"trigger.grains=-1"}), bad, {"[trigger] grains", "-1"}},
      {"trigger height NaN", set({"trigger.low_D=nan"}), bad, {"[trigger] low_D", "nan"}},
      {"perturbation probability 2", set({"perturbation.probability=2"}), bad, {"[perturbation] probability", "0 to 1"}},
      {"perturbation interval 0", set({"perturbation.interval_s=0"}), bad, {"[perturbation] interval_s", "value 0"}},
      // [wind]
      {"shields 100", set({"wind.shields=100"}), bad, {"[wind] shields", "100", "1e-4 to 10"}},
      {"shields NaN", set({"wind.shields=nan"}), bad, {"[wind] shields", "nan"}},
      {"shear velocity inf", set({"wind.shear_velocity_m_s=inf"}), bad, {"[wind] shear_velocity_m_s", "inf"}},
      {"sweeps 0", set({"wind.shields=0.1", "wind.sweeps_per_step=0"}), bad, {"[wind] sweeps_per_step", "1 to 1000"}},
      {"relaxation 2", set({"wind.shields=0.1", "wind.relaxation=2"}), bad, {"[wind] relaxation", "0 < w <= 1"}},
      {"initial sweeps negative", set({"wind.shields=0.1", "wind.initial_sweeps=-5"}), bad, {"[wind] initial_sweeps", "-5"}},
      {"roughness negative", set({"wind.shields=0.1", "wind.roughness_D=-1"}), bad, {"[wind] roughness_D", "-1"}},
      {"bed-height rule unknown", set({"wind.shields=0.1", "wind.bed_height_rule=guess"}), bad, {"[wind] bed_height_rule", "\"guess\""}},
      {"packing ratio 1", set({"wind.shields=0.1", "wind.bed_packing_ratio=1"}), bad, {"[wind] bed_packing_ratio", "0 < ratio < 1"}},
      {"wind threshold NaN", set({"wind.shields=0.1", "wind.wind_threshold=nan"}), bad, {"[wind] wind_threshold", "nan"}},
      {"interpolation unknown", set({"wind.shields=0.1", "wind.interpolation=cubic"}), bad, {"[wind] interpolation", "\"cubic\""}},
      {"grid too fine", set({"wind.shields=0.1", "wind.grid_D=0.01"}), bad, {"[wind] grid_D", "0.01", "0.05 to 5"}},
      {"lift a string", set({"wind.shields=0.1", "wind.lift=on"}), bad, {"[wind] lift", "true or false"}},
      {"lift ratio negative", set({"wind.shields=0.1", "wind.lift_ratio=-1"}), bad, {"[wind] lift_ratio", "-1"}},
      {"drag along x a number", set({"wind.shields=0.1", "wind.drag_x_only=3"}), bad, {"[wind] drag_x_only"}},
      // [measure]
      {"flux interval 0", set({"measure.flux_interval_s=0"}), bad, {"[measure] flux_interval_s", "value 0"}},
      {"profiles from NaN", set({"measure.profiles_from_s=nan"}), bad, {"[measure] profiles_from_s", "nan"}},
      {"profiles interval inf", set({"measure.profiles_interval_s=inf"}), bad, {"[measure] profiles_interval_s", "inf"}},
      {"slice 0", set({"measure.slice_D=0"}), bad, {"[measure] slice_D", "value 0"}},
      {"flux area negative", set({"measure.flux_area_D2=-1"}), bad, {"[measure] flux_area_D2", "-1"}},
      {"stop when settled a number", set({"measure.stop_when_settled=1"}), bad, {"[measure] stop_when_settled"}},
      {"stop above the bed -inf", set({"measure.stop_above_bed_D=-inf"}), bad, {"[measure] stop_above_bed_D", "-inf"}},
      {"airborne flux below the bed", set({"measure.flux_above_bed_D=-1"}), bad, {"[measure] flux_above_bed_D", "-1", "0 to 1e4"}},
      // [output]
      {"directory a number", set({"output.directory=5"}), bad, {"[output] directory", "must be a string"}},
      {"series interval below a step", set({"output.series_interval_s=1e-9"}), bad, {"[output] series_interval_s", "1e-09"}},
      {"snapshot interval negative", set({"output.snapshot_interval_s=-1"}), bad, {"[output] snapshot_interval_s", "-1"}},
      {"checkpoint interval a fraction", set({"output.checkpoint_interval_steps=1.5"}), bad,
       {"[output] checkpoint_interval_steps", "integer"}},
      {"progress a string", set({"output.progress=\"no\""}), bad, {"[output] progress"}},
      // [[grain]]
      {"grain at NaN", grain("x = nan\ny = 2.0\n"), bad, {"[[grain]] #1 x", "nan"}},
      {"grain velocity inf", grain("x = 5.0\ny = 2.0\nvy = -inf\n"), bad, {"[[grain]] #1 vy", "-inf"}},
      {"grain diameter negative", grain("x = 5.0\ny = 2.0\nd = -1\n"), bad, {"[[grain]] #1 d", "-1"}},
      {"grain outside the box", grain("x = 12.0\ny = 2.0\n"), bad, {"grain 0", "outside the box"}},
      // The file system: the scene file, the grain file, the output directory.
      {"scene path is a directory", [](const fs::path& dir) { fs::create_directory(dir / "scene.d"); return (dir / "scene.d").string(); },
       bad, {"scene.d", "is a directory"}},
      {"scene file missing", [](const fs::path& dir) { return (dir / "missing.toml").string(); }, bad, {"missing.toml", "no such file"}},
      {"grain file missing", grain_file(""), bad, {"[bed] file", "bed.txt", "no such file"}},
      {"grain file is a directory", grain_file("", "bed.d"), bad, {"[bed] file", "bed.d", "is a directory"}},
      {"grain file header not a number", grain_file("# box: 0 ten xlo xhi ; 0 20 ylo yhi ; -0.5 0.5 zlo zhi\n1 5 2 0\n"), bad,
       {"[bed] file", "bed.txt:1", "xhi", "'ten'"}},
      {"grain file header NaN", grain_file("# box: 0 10 xlo xhi ; 0 nan ylo yhi ; -0.5 0.5 zlo zhi\n1 5 2 0\n"), bad,
       {"[bed] file", "yhi", "'nan'"}},
      {"grain file row not numbers", grain_file(header + "1 five 2 0\n"), bad, {"[bed] file", "bed.txt:2", "diameter x y z"}},
      {"grain file without a header", grain_file("1 5 2 0\n"), bad, {"[bed] file", "no '# box: ...' header"}},
      {"grain file box of another length", grain_file("# box: 0 12 xlo xhi ; 0 20 ylo yhi ; -0.5 0.5 zlo zhi\n1 5 2 0\n"), bad,
       {"[domain] length_D = 10", "does not match the grain file"}},
      {"output directory is a file", output_at_a_file(""), io, {"[output] directory", "blocker", "cannot create it"}},
      {"output directory inside a file", output_at_a_file("out"), io, {"[output] directory", "blocker/out", "cannot create it"}},
      // The command line.
      {"--resume without a checkpoint", [](const fs::path& dir) { return set({})(dir) + " --resume"; }, bad, {"--resume", "no checkpoint"}},
      {"an unknown option", [](const fs::path& dir) { return set({})(dir) + " --frobnicate"; }, bad, {"--frobnicate"}},
      {"steps to stop after, a word", [](const fs::path& dir) { return set({})(dir) + " --stop-after-steps ten"; }, bad,
       {"--stop-after-steps"}},
  };
  EXPECT_GE(rows.size(), 40u);
  for (const Row& row : rows) {
    test::TempDir dir("bad-input");
    const std::string arguments = row.arguments(dir.path());
    const std::set<std::string> before = files_under(dir.path());
    const fs::path log = dir.path().parent_path() / (dir.path().filename().string() + ".log");
    const int code = test::run_saltation(arguments, log);
    const std::string message = test::file_bytes(log);
    fs::remove(log);
    EXPECT_EQ(code, row.code) << row.what << ":\n" << message;
    for (const std::string& part : row.named)
      EXPECT_NE(message.find(part), std::string::npos) << row.what << ": \"" << part << "\" not in the message:\n" << message;
    for (const std::string& file : files_under(dir.path())) {
      if (before.count(file)) continue;
      EXPECT_TRUE(file.ends_with(".partial")) << row.what << ": " << file << " was left under its final name";
    }
  }
}

// The base scene itself runs (exit 0) and writes its outputs, so that the rows above fail for
// their one mistake; stopped early it exits 3 (interrupted) with a checkpoint to continue from.
TEST(BadInput, TheBaseSceneRunsAndAStoppedRunExitsInterrupted) {
  test::TempDir dir("bad-input-base");
  const std::string scene = set({})(dir.path());
  EXPECT_EQ(test::run_saltation(scene, dir / "ok.log"), exit_code::ok) << test::file_bytes(dir / "ok.log");
  EXPECT_TRUE(fs::exists(dir / "out" / "final.h5"));
  fs::remove_all(dir / "out");
  test::write_text(dir / "scene.toml", with_settings(test::file_bytes(dir / "scene.toml"), "scene.toml",
                                                     {"output.checkpoint_interval_steps=10"}));
  EXPECT_EQ(test::run_saltation(scene + " --stop-after-steps 10", dir / "stop.log"), exit_code::interrupted)
      << test::file_bytes(dir / "stop.log");
  EXPECT_TRUE(fs::exists(dir / "out" / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir / "out" / "final.h5"));
}

// `saltation --help` lists the exit codes.
TEST(BadInput, HelpListsTheExitCodes) {
  test::TempDir dir("bad-input-help");
  ASSERT_EQ(test::run_saltation("--help", dir / "help.log"), exit_code::ok);
  const std::string help = test::file_bytes(dir / "help.log");
  for (const char* line : {"Exit codes:", "  0  done", "  2  bad input", "  3  interrupted", "  4  I/O failure",
                           "  5  numerical failure", "  6  internal error", "max_overlap_D"})
    EXPECT_NE(help.find(line), std::string::npos) << line;
}

}  // namespace
}  // namespace saltation
