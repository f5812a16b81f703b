// scene_fuzz: the scene parser (core/io/scene.cpp) under seeded random mutations of valid scenes
// (scenes/*.toml and cases/*/scene.toml by default). Each mutated scene, with or without a few
// `--set` settings over it (with_settings), must either parse or be refused with the project's
// error for bad input, std::invalid_argument, whose message starts with where the mistake is (the
// file, or the --set setting): never crash, hang, or throw anything else. A scene that parses has
// its canonical text written too (the run store's key: every value dumped). A fixed number of
// mutations runs in the unit tests (same seed, same inputs); `--seconds` runs longer, e.g.
//   build/tests/scene_fuzz --seconds 600 --seed 7
// A failure prints its seed and mutation number (rerun with the same --seed and --mutations to
// reproduce it) and the mutated text.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "io/scene.hpp"

#ifndef SALTATION_SOURCE_DIR
#error "SALTATION_SOURCE_DIR (the repository, for the default scenes) must be defined by the build"
#endif

namespace fs = std::filesystem;
using saltation::canonical_text;
using saltation::parse_scene;
using saltation::with_settings;

namespace {

const std::string source = "fuzzed.toml";

// Values at the edges of what the keys take: zero and signs, the limits of doubles and of 64-bit
// integers, non-finite values, other types, and text that TOML has to escape.
const std::vector<std::string> edge_values = {
    "0", "-0", "1", "-1", "2", "3", "0.5", "1e300", "-1e300", "1e-300", "5e-324", "1.7976931348623157e308", "nan", "inf",
    "-inf", "+inf", "9223372036854775807", "-9223372036854775808", "9223372036854775808", "18446744073709551615",
    "4294967296", "100000000", "1e19", "0x7fffffffffffffff", "0b1", "1_000", "true", "false", "\"\"", "\"sphere\"",
    "\"disk\"", "\"file\"", "\"grains\"", "\"generate\"", "\"linear\"", "\"/\"", "\"\\u0000\"", "'x'", "[]", "[1, 2]", "{}",
    "{ a = 1 }", "1979-05-27", "07:32:00", "\"a\\\"b\"", "[[1]]", "\"\n\"", "1e4", "10000", "0.01", "700"};

const std::vector<std::string> headers = {"[scene]", "[domain]", "[material]", "[contact]", "[bed]", "[trigger]",
                                          "[perturbation]", "[wind]", "[measure]", "[output]", "[[grain]]",
                                          "[nothing]", "[scene.deeper]", "[[scene]]", "[\"wind\"]", "[grain]"};

// Every `key =` spelled in the seeds, and a few the schema does not have.
std::vector<std::string> keys_of(const std::vector<std::string>& seeds) {
  std::vector<std::string> keys = {"unknown", "d", "x", "vy", "grain", "scene"};
  for (const std::string& text : seeds) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      const auto eq = line.find('=');
      const auto start = line.find_first_not_of(' ');
      if (eq == std::string::npos || start == std::string::npos || line[start] == '#') continue;
      const auto end = line.find_last_not_of(' ', eq - 1);
      if (end != std::string::npos && end >= start) keys.push_back(line.substr(start, end - start + 1));
    }
  }
  return keys;
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::vector<std::string> seeds) : random_(seed), seeds_(std::move(seeds)), keys_(keys_of(seeds_)) {}

  // A seed scene with one to four mutations.
  std::string scene() {
    std::string text = pick(seeds_);
    for (std::uint64_t k = 0, n = 1 + below(4); k < n; ++k) mutate(text);
    return text;
  }
  // Zero to two `section.key=value` settings (most often none).
  std::vector<std::string> settings() {
    std::vector<std::string> out;
    if (below(4) != 0) return out;
    for (std::uint64_t k = 0, n = 1 + below(2); k < n; ++k) {
      std::string section = pick(headers);
      section = section.substr(section.find_first_not_of('['));
      section = section.substr(0, section.find(']'));
      std::string setting = section + "." + pick(keys_) + "=" + pick(edge_values);
      if (below(4) == 0) mutate(setting);
      out.push_back(setting);
    }
    return out;
  }

 private:
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : random_() % n; }  // portable, unlike std's distributions
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }

  // A value's place: from after an '=' to the end of its line.
  bool value_span(const std::string& text, std::size_t& from, std::size_t& to) {
    for (int tries = 0; tries < 8; ++tries) {
      const std::size_t eq = text.find('=', below(text.size() + 1));
      if (eq == std::string::npos) continue;
      from = eq + 1, to = std::min(text.find('\n', from), text.size());
      return true;
    }
    return false;
  }

  void mutate(std::string& text) {
    const std::size_t at = below(text.size() + 1), span = 1 + below(below(4) == 0 ? 64 : 8);
    std::size_t from = 0, to = 0;
    switch (below(9)) {
      case 0:  // a value replaced by one at the edges
        if (value_span(text, from, to)) text.replace(from, to - from, " " + pick(edge_values));
        break;
      case 1:  // a key renamed to another one
        if (value_span(text, from, to)) {
          const std::size_t eq = from - 1, line = eq == 0 ? std::string::npos : text.rfind('\n', eq - 1);
          const std::size_t start = line == std::string::npos ? 0 : line + 1;
          text.replace(start, eq - start, pick(keys_) + " ");
        }
        break;
      case 2:  // a line inserted: a section header or a key with a value
        text.insert(text.find('\n', at) == std::string::npos ? text.size() : text.find('\n', at) + 1,
                    (below(2) ? pick(headers) : pick(keys_) + " = " + pick(edge_values)) + "\n");
        break;
      case 3:  // one byte replaced by any byte
        if (!text.empty()) text[std::min(at, text.size() - 1)] = static_cast<char>(below(256));
        break;
      case 4:  // a span removed
        text.erase(std::min(at, text.size()), span);
        break;
      case 5: {  // a span of this or another seed copied in
        const std::string& other = pick(seeds_);
        const std::size_t start = below(other.size() + 1);
        text.insert(std::min(at, text.size()), other.substr(start, span));
        break;
      }
      case 6:  // a TOML punctuation mark inserted
        text.insert(std::min(at, text.size()), 1, "[]{}=\"',.#\n\\ "[below(14)]);
        break;
      case 7:  // cut off
        text.resize(std::min(at, text.size()));
        break;
      default:  // a digit changed, so that numbers move within and out of their ranges
        for (std::size_t k = at; k < text.size(); ++k)
          if (text[k] >= '0' && text[k] <= '9') {
            text[k] = static_cast<char>('0' + below(10));
            break;
          }
    }
  }

  std::mt19937_64 random_;
  std::vector<std::string> seeds_, keys_;
};

// What a crash or a hang leaves on stderr: the input it happened on (from a signal handler, so with
// write(2) alone).
const std::string* current = nullptr;
void report_signal(int signal) {
  const char* what = signal == SIGALRM ? "\nscene_fuzz: a parse took too long (a hang) on:\n" : "\nscene_fuzz: crashed on:\n";
  [[maybe_unused]] auto w = ::write(2, what, std::char_traits<char>::length(what));
  if (current) w = ::write(2, current->data(), current->size());
  std::signal(signal, SIG_DFL);
  std::raise(signal == SIGALRM ? SIGABRT : signal);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> default_seeds() {
  const fs::path root = SALTATION_SOURCE_DIR;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(root / "scenes"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  for (const auto& e : fs::directory_iterator(root / "cases"))
    if (fs::exists(e.path() / "scene.toml")) files.push_back(e.path() / "scene.toml");
  std::sort(files.begin(), files.end());  // the same seeds in the same order on every machine
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scene_fuzz: the scene parser under seeded random mutations of valid scenes"};
  std::uint64_t seed = 1, mutations = 0;
  double seconds = 0.0;
  unsigned hang_seconds = 10;
  std::vector<std::string> files;
  app.add_option("--seed", seed, "seed of the mutations");
  app.add_option("--mutations", mutations, "this many mutated scenes (0: as many as --seconds allows)");
  app.add_option("--seconds", seconds, "run for this long (with --mutations 0)")->check(CLI::NonNegativeNumber);
  app.add_option("--hang-seconds", hang_seconds, "a parse that takes longer is a hang")->check(CLI::Range(1u, 3600u));
  app.add_option("scenes", files, "valid scenes to mutate (default: scenes/*.toml, cases/*/scene.toml)")->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  if (mutations == 0 && seconds == 0) mutations = 1000;

  std::vector<std::string> seeds;
  for (const fs::path& f : files.empty() ? default_seeds() : std::vector<fs::path>(files.begin(), files.end())) {
    seeds.push_back(read_file(f));
    try {
      parse_scene(seeds.back(), f.string());
    } catch (const std::exception& e) {
      std::cerr << "scene_fuzz: the seed " << f << " is not a valid scene: " << e.what() << "\n";
      return 2;
    }
  }
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM}) std::signal(s, report_signal);

  Mutator mutator(seed, seeds);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t done = 0, parsed = 0, refused = 0, failures = 0;
  double slowest = 0.0;  // seconds, of one mutated scene: how far from a hang
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (; mutations ? done < mutations : elapsed() < seconds; ++done) {
    const std::string text = mutator.scene();
    const std::vector<std::string> settings = mutator.settings();
    std::string input = text;
    for (const std::string& s : settings) input += "\n# --set " + s;
    current = &input;
    ::alarm(hang_seconds);
    const auto parse_start = std::chrono::steady_clock::now();
    std::string failure;
    try {
      canonical_text(parse_scene(with_settings(text, source, settings), source));  // a run's key, from every value
      ++parsed;
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      if (message.rfind(source + ":", 0) == 0 || message.rfind("--set ", 0) == 0) ++refused;
      else failure = "refused without saying where: " + message;
    } catch (const std::exception& e) {
      failure = std::string("threw ") + typeid(e).name() + " (not std::invalid_argument): " + e.what();
    } catch (...) {
      failure = "threw something that is not a std::exception";
    }
    ::alarm(0);
    current = nullptr;
    slowest = std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - parse_start).count());
    if (failure.empty()) continue;
    std::cerr << "scene_fuzz: seed " << seed << ", mutation " << done + 1 << ": " << failure << "\n";
    if (++failures <= 3) std::cerr << "--- input:\n" << input << "\n---\n";  // the first few in full
  }
  std::printf("scene_fuzz: %llu mutated scenes of %zu seeds (seed %llu, %.1f s): %llu parsed, %llu refused, %llu failures; "
              "slowest %.1f ms\n",
              static_cast<unsigned long long>(done), seeds.size(), static_cast<unsigned long long>(seed), elapsed(),
              static_cast<unsigned long long>(parsed), static_cast<unsigned long long>(refused),
              static_cast<unsigned long long>(failures), 1e3 * slowest);
  return failures == 0 ? 0 : 1;
}
