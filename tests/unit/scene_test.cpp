// Scene files (io/scene.hpp): every mistake a user can make is refused with a message that names
// the file, the section, the key and what is wrong; a scene that fails while its grains are built
// leaves nothing behind; `saltation --help` documents every key of the schema.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "run/scene_run.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

#ifndef SALTATION_BINARY
#error "SALTATION_BINARY (the path of the saltation runner) must be defined by the build"
#endif

namespace saltation {
namespace {

const std::string source = "scene.toml";

// A small valid scene; each bad scene below differs from it in one place. `directory` and the
// extra text go in as given.
std::string scene(const std::string& contact = "tau_c = 0.05\nrestitution = 0.7\n",
                  const std::string& bed = "source = \"grains\"\n",
                  const std::string& output = "directory = \"unused-output\"\nprogress = false\n",
                  const std::string& grains = "[[grain]]\nx = 5.0\ny = 2.0\n", const std::string& extra = "") {
  return "[scene]\ndimension = 2\nseed = 1\nduration_s = 0.001\n\n"
         "[domain]\nlength_D = 10\nheight_D = 20\n\n"
         "[contact]\n" + contact + "\n[bed]\n" + bed + "\n[output]\n" + output + "\n" + extra + grains;
}

// `text` with the first `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the scene");
  return text.replace(at, from.size(), to);
}

std::string parse_error(const std::string& text) {
  try {
    parse_scene(text, source);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, TheBaseSceneIsValid) {
  const Scene s = parse_scene(scene(), source);
  EXPECT_EQ(s.setup.box.dimension, 2);
  EXPECT_EQ(s.setup.box.width, 1.3);  // the 2D default slab (L2103-2107)
  EXPECT_EQ(s.grains.size(), 1u);
  EXPECT_EQ(s.output_directory, "unused-output");
}

struct Bad {
  std::string what;      // the mistake
  std::string text;      // the scene
  std::string message;   // a substring the error must contain
};

// One mistake each; the message must contain the named substring and start with the file name.
TEST(Scene, BadScenesAreRefusedWithAMessageNamingTheProblem) {
  const std::string grains_source = "source = \"grains\"\n", out = "directory = \"x\"\n";
  const std::vector<Bad> all = {
      {"unknown key", scene("tau_c = 0.05\nstifness = 3.0\n"), "scene.toml: [contact] stifness: unknown key"},
      {"unknown section", scene() + "\n[wnid]\nu_star = 0.3\n", "scene.toml: unknown section [wnid]"},
      {"wind without a strength", scene() + "\n[wind]\nfeedback = true\n", "set exactly one of shields and shear_velocity_m_s"},
      {"wind with both strengths", scene() + "\n[wind]\nshields = 0.1\nshear_velocity_m_s = 0.5\n", "both are set"},
      {"negative shields", scene() + "\n[wind]\nshields = -0.1\n", "[wind] shields: value -0.1 is out of range"},
      {"unknown bed-height rule", scene() + "\n[wind]\nshields = 0.1\nbed_height_rule = \"guess\"\n",
       "[wind] bed_height_rule: value \"guess\" is not one of"},
      {"wind grid too fine", scene() + "\n[wind]\nshields = 0.1\ngrid_D = 0.01\n",
       "[wind] grid_D: value 0.01 is out of range: 0.05 to 5"},
      {"wind grid too coarse", scene() + "\n[wind]\nshields = 0.1\ngrid_D = 6\n", "[wind] grid_D: value 6 is out of range: 0.05 to 5"},
      {"wrong type: string for a number", scene("tau_c = \"0.05\"\n"), "[contact] tau_c: must be a number"},
      {"wrong type: number for a bool", scene("tau_c = 0.05\n", grains_source, out + "progress = 1\n"),
       "[output] progress: must be true or false"},
      {"wrong type: fraction for an integer", replaced(scene(), "seed = 1\n", "seed = 1.5\n"), "[scene] seed: must be an integer"},
      {"restitution 0", scene("restitution = 0\n"), "[contact] restitution: value 0 is out of range: 0 < e <= 1"},
      {"restitution 1.5", scene("restitution = 1.5\n"), "[contact] restitution: value 1.5 is out of range: 0 < e <= 1"},
      {"wall restitution 0", scene("restitution_wall = 0.0\n"), "[contact] restitution_wall: value 0 is out of range"},
      {"negative tau_c", scene("tau_c = -0.05\n"), "[contact] tau_c: value -0.05 is out of range: must be > 0"},
      {"dimension 4", replaced(scene(), "dimension = 2\n", "dimension = 4\n"),
       "[scene] dimension: value 4 is out of range: 2 to 3"},
      {"generate without layers or grains", scene("tau_c = 0.05\n", "source = \"generate\"\n", out, ""),
       "scene.toml: [bed]: source = \"generate\" needs 'layers' or 'grains'"},
      {"grains source without grains", scene("tau_c = 0.05\n", grains_source, out, ""), "needs at least one [[grain]] table"},
      {"unknown bed source", scene("tau_c = 0.05\n", "source = \"sandpit\"\n"), "[bed] source: value \"sandpit\" is not one of"},
      {"unknown grain key", scene("tau_c = 0.05\n", grains_source, out, "[[grain]]\nx = 1\nq = 2\n"), "[[grain]] #1: unknown key 'q'"},
      {"too coarse steps_per_contact", scene("tau_c = 0.05\nrestitution = 0.01\nsteps_per_contact = 3\n"),
       "steps_per_contact = 3 is too coarse a time step"},
      {"series interval below one step", scene("tau_c = 0.05\n", grains_source, out + "series_interval_s = 1e-9\n"),
       "[output] series_interval_s: value 1e-09 is shorter than one time step"},
  };
  for (const Bad& b : all) {
    const std::string message = parse_error(b.text);
    ASSERT_FALSE(message.empty()) << b.what << ": the scene was accepted:\n" << b.text;
    EXPECT_NE(message.find(b.message), std::string::npos) << b.what << ": got \"" << message << "\", expected it to contain \"" << b.message << "\"";
    EXPECT_EQ(message.rfind(source, 0), 0u) << b.what << ": the message does not start with the file name: " << message;
  }
  // A case's scene has no [output] (the case decides where runs go); the scene runner needs one.
  const Scene no_directory = parse_scene(scene("tau_c = 0.05\n", grains_source, "progress = false\n"), source);
  try {
    run_scene(no_directory);
    FAIL() << "the runner accepted a scene without [output] directory";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scene.toml: [output] directory is required"), std::string::npos) << e.what();
  }
}

// A scene's canonical text lists every key that sets what a run computes, with its default filled
// in: a run's key (cases/common/run_store.hpp) cannot forget one. Settings (--set) change the
// value they name (and the values that default to it: the bed's seed); the output keys do not
// enter it (where a run writes does not change what it computes).
TEST(Scene, CanonicalTextHasEveryKeyAndSettingsChangeOnlyTheirOwn) {
  const Scene base = parse_scene(scene(), source);
  const std::string text = canonical_text(base);
  for (const char* key : {"scene.seed = 1\n", "contact.tau_c = 0.050000000000000003\n", "contact.tangential_dashpot = true\n",
                          "contact.calibrated_restitution = true\n", "material.grain_mass = \"disk\"\n", "trigger.grains = 0\n",
                          "perturbation.probability = 0.0\n", "measure.stop_when_settled = false\n", "wind = off\n"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " missing from\n" << text;
  EXPECT_EQ(text.find("output."), std::string::npos) << text;
  const Scene windy = parse_scene(with_settings(scene(), source, {"wind.shields=0.05", "wind.interpolation=linear"}), source);
  EXPECT_TRUE(windy.wind_on);
  EXPECT_EQ(windy.wind.shields, 0.05);
  EXPECT_FALSE(windy.wind.log_interpolation);
  // A value keeps every digit through the settings' TOML text (a run's theta is written to 17).
  const Scene exact = parse_scene(with_settings(scene(), source, {"wind.shields=0.12345678901234567"}), source);
  EXPECT_EQ(exact.wind.shields, 0.12345678901234567);
  const Scene reseeded = parse_scene(with_settings(scene(), source, {"scene.seed = 7"}), source);
  std::string expected = text;
  expected.replace(expected.find("scene.seed = 1\n"), 15, "scene.seed = 7\n");
  expected.replace(expected.find("bed.seed = 1\n"), 13, "bed.seed = 7\n");  // its default is the scene's seed
  EXPECT_EQ(canonical_text(reseeded), expected);
  EXPECT_THROW(with_settings(scene(), source, {"wind"}), std::invalid_argument);
  EXPECT_THROW(with_settings(scene(), source, {"nosuch.key=1"}), std::invalid_argument);
  EXPECT_THROW(parse_scene(with_settings(scene(), source, {"contact.nosuch=1"}), source), std::invalid_argument);
}

// [measure] flux_above_bed_D enters the canonical text only when set: the runs of every scene
// without it keep their text and their run key (cases/common/run_store.hpp).
TEST(Scene, AirborneFluxKeyIsWrittenOnlyWhenSet) {
  const Scene base = parse_scene(scene(), source);
  EXPECT_TRUE(std::isnan(base.measure.flux_above_bed_D));
  EXPECT_EQ(canonical_text(base).find("flux_above_bed_D"), std::string::npos);
  const Scene airborne = parse_scene(with_settings(scene(), source, {"measure.flux_above_bed_D = 1"}), source);
  EXPECT_EQ(airborne.measure.flux_above_bed_D, 1.0);
  std::string expected = canonical_text(base), text = canonical_text(airborne);
  const std::size_t at = text.find("measure.flux_above_bed_D = 1.0\n");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_EQ(text.erase(at, std::string("measure.flux_above_bed_D = 1.0\n").size()), expected);
}

// A --set value that is neither TOML nor a plain word (a lone quote, a control character: found by
// tests/fuzz/scene_fuzz.cpp) is bad input, refused naming the setting; it used to escape as the
// TOML library's own exception.
TEST(Scene, ASettingThatIsNoValueIsRefusedNamingIt) {
  for (const std::string setting : {"wind.interpolation=a\"b", "wind.interpolation=a\x01", "scene.seed=\\5"}) {
    try {
      with_settings(scene(), source, {setting});
      ADD_FAILURE() << setting << " was taken";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--set " + setting + ": ", 0), 0u) << e.what();
    }
  }
}

// A TOML syntax error names the line it is on.
TEST(Scene, SyntaxErrorNamesTheLine) {
  const std::string text = scene("tau_c = = 0.05\n");
  std::istringstream lines(text);
  std::string line;
  int number = 0, bad_line = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (line == "tau_c = = 0.05") bad_line = number;
  }
  ASSERT_GT(bad_line, 0);
  const std::string message = parse_error(text);
  EXPECT_NE(message.find(source + ":" + std::to_string(bad_line) + ":"), std::string::npos) << message;
}

// A grain outside the box passes the parser (it is a property of the grains, known only once they
// are built) and fails in run_scene before anything is written: the output directory is not
// created, or stays empty.
TEST(Scene, GrainOutsideTheBoxFailsBeforeWritingAnything) {
  test::TempDir tmp("scene-outside");
  for (const std::string& grain : {std::string("[[grain]]\nx = 12.0\ny = 2.0\n"),   // beyond length_D = 10
                                   std::string("[[grain]]\nx = 5.0\ny = -1.0\n"),   // below the wall
                                   std::string("[[grain]]\nx = 5.0\ny = 2.0\nz = 0.5\n")}) {  // off the 2D plane
    const auto out = tmp.path() / "out";
    const std::string text = scene("tau_c = 0.05\n", "source = \"grains\"\n",
                                   "directory = \"" + out.string() + "\"\nprogress = false\n", grain);
    const Scene s = parse_scene(text, source);
    std::ostringstream log;
    try {
      run_scene(s, RunOptions{false, 0, &log});
      FAIL() << "a scene with a grain outside the box ran:\n" << grain;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("is outside the box"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(test::empty_or_absent(out)) << "files left in " << out;
  }
}

// The base scene runs and writes what it should, so the test above is not passing for want of a
// scene that can run at all.
TEST(Scene, TheBaseSceneRuns) {
  test::TempDir tmp("scene-base");
  const auto out = tmp.path() / "out";
  const Scene s = parse_scene(scene("tau_c = 0.05\n", "source = \"grains\"\n", "directory = \"" + out.string() + "\"\nprogress = false\n"), source);
  std::ostringstream log;
  const RunSummary summary = run_scene(s, RunOptions{false, 0, &log});
  EXPECT_TRUE(summary.completed);
  EXPECT_TRUE(std::filesystem::exists(out / "series.tsv"));
  EXPECT_TRUE(std::filesystem::exists(out / "final.h5"));
}

// The schema, as the parser knows it: its sections from the unknown-section message, and each
// section's keys from its unknown-key message (both are generated from the schema table).
std::vector<std::pair<std::string, std::vector<std::string>>> schema_from_errors() {
  auto words_after = [](const std::string& message, const std::string& marker) {
    const auto at = message.find(marker);
    if (at == std::string::npos) throw std::runtime_error("no '" + marker + "' in: " + message);
    const auto end = message.find(')', at);
    std::istringstream in(message.substr(at + marker.size(), end - at - marker.size()));
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    return words;
  };
  std::vector<std::pair<std::string, std::vector<std::string>>> schema;
  for (const std::string& bracketed : words_after(parse_error(scene() + "\n[nonsense]\n"), "(known:")) {
    if (bracketed.rfind("[[", 0) == 0) continue;  // [[grain]]: its keys are fixed (d x y z vx vy vz)
    const std::string section = bracketed.substr(1, bracketed.size() - 2);
    // An unknown key in that section, in an otherwise valid scene.
    std::string text = scene();
    const auto header = text.find("[" + section + "]\n");
    if (header == std::string::npos) text += "\n[" + section + "]\nzz_not_a_key = 1\n";
    else text.insert(header + section.size() + 3, "zz_not_a_key = 1\n");
    schema.emplace_back(section, words_after(parse_error(text), "(known in [" + section + "]:"));
  }
  return schema;
}

std::string help_output() {
  std::string out;
  FILE* pipe = popen(SALTATION_BINARY " --help 2>&1", "r");
  if (!pipe) throw std::runtime_error("cannot run " SALTATION_BINARY);
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("saltation --help exited with status " + std::to_string(status) + ":\n" + out);
  return out;
}

// `saltation --help` lists every key of the schema under its section, and the reference text it
// prints (scene_reference) lists no key that the parser does not know.
TEST(Scene, HelpListsEveryKeyOfTheSchema) {
  const auto schema = schema_from_errors();
  ASSERT_GE(schema.size(), 6u);
  std::size_t keys = 0;
  const std::string help = help_output();
  const std::string reference = scene_reference();
  for (const std::string& text : {help, reference}) {
    for (const auto& [section, names] : schema) {
      const auto start = text.find("\n[" + section + "]\n");
      ASSERT_NE(start, std::string::npos) << "no [" << section << "] in:\n" << text;
      const auto end = text.find("\n[", start + 1);
      const std::string block = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
      for (const std::string& name : names) {
        EXPECT_NE(block.find("\n  " + name + " ("), std::string::npos) << "[" << section << "] " << name << " is not documented";
        ++keys;
      }
    }
    EXPECT_NE(text.find("[[grain]]"), std::string::npos);
  }
  EXPECT_GE(keys, 2u * 30u);  // the schema has 30-odd keys; each looked up in both texts
  // Conversely: every "  name (" line of the reference belongs to the schema.
  std::set<std::string> known;
  for (const auto& [section, names] : schema)
    for (const auto& n : names) known.insert(section + "." + n);
  std::istringstream lines(reference);
  std::string section;
  for (std::string line; std::getline(lines, line);) {
    if (line.size() > 2 && line.front() == '[' && line[1] != '[') section = line.substr(1, line.find(']') - 1);
    if (line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ' && line.find(" (") != std::string::npos &&
        section != "" && line.find("d, x, y, z") == std::string::npos) {
      const std::string name = line.substr(2, line.find(" (") - 2);
      EXPECT_TRUE(known.count(section + "." + name)) << "the reference documents [" << section << "] " << name << ", which the parser rejects";
    }
  }
}

}  // namespace
}  // namespace saltation
