// saltation: runs one scene file. `saltation --help` lists every scene key.
#include <CLI/CLI.hpp>

#include <iostream>

#include "app/build_info.hpp"
#include "exit_codes.hpp"
#include "io/checkpoint.hpp"
#include "io/scene.hpp"
#include "run/scene_run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"saltation: DEM of wind-blown sand. Runs one scene file (TOML) and writes its outputs."};
  std::string scene_file;
  saltation::RunOptions options;
  app.set_version_flag("--version", saltation::version_line("saltation", saltation::this_build()));
  app.add_option("scene", scene_file, "scene file (TOML); the keys are listed below")->required();
  app.add_flag("--resume", options.resume, "continue from <output>/checkpoint.h5, bit for bit");
  app.add_option("--stop-after-steps", options.stop_after_steps,
                 "stop with a checkpoint once this many steps are done (for tests of --resume)");
  app.footer("\nScene keys (section, key, type, default, meaning):\n" + saltation::scene_reference());
  CLI11_PARSE(app, argc, argv);
  namespace exit_code = saltation::exit_code;
  try {
    const saltation::Scene scene = saltation::read_scene_file(scene_file);
    saltation::run_scene(scene, options);
  } catch (const saltation::CorruptCheckpoint& e) {
    std::cerr << "saltation: error: " << e.what() << "\n";
    return exit_code::io_failure;
  } catch (const std::exception& e) {
    std::cerr << "saltation: error: " << e.what() << "\n";
    return exit_code::bad_input;
  }
  return exit_code::ok;
}
