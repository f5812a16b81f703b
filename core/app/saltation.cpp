// saltation: runs one scene file. `saltation --help` lists every scene key.
#include <CLI/CLI.hpp>

#include <iostream>

#include "app/build_info.hpp"
#include "exit_codes.hpp"
#include "io/checkpoint.hpp"
#include "io/scene.hpp"
#include "run/interrupt.hpp"
#include "run/scene_run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"saltation: DEM of wind-blown sand. Runs one scene file (TOML) and writes its outputs."};
  std::string scene_file;
  saltation::RunOptions options;
  options.build = saltation::this_build();
  app.set_version_flag("--version", saltation::version_line("saltation", options.build));
  app.add_option("scene", scene_file, "scene file (TOML); the keys are listed below")->required();
  auto* resume = app.add_flag("--resume", options.resume, "continue from <output>/checkpoint.h5, bit for bit");
  app.add_flag("--overwrite", options.overwrite,
               "remove the outputs of an earlier run in [output] directory first (without it, a directory holding "
               "another scene's outputs or an unfinished run is refused)")
      ->excludes(resume);
  app.add_option("--stop-after-steps", options.stop_after_steps,
                 "stop with a checkpoint once this many steps are done (for tests of --resume)");
  app.footer("\nSIGTERM or SIGINT (Ctrl-C) stops the run with a checkpoint (exit status 3); --resume continues it."
             "\n\nScene keys (section, key, type, default, meaning):\n" + saltation::scene_reference());
  CLI11_PARSE(app, argc, argv);
  saltation::stop_on_signals();
  namespace exit_code = saltation::exit_code;
  try {
    const saltation::Scene scene = saltation::read_scene_file(scene_file);
    if (saltation::run_scene(scene, options).signal) return exit_code::interrupted;
  } catch (const saltation::CorruptCheckpoint& e) {
    std::cerr << "saltation: error: " << e.what() << "\n";
    return exit_code::io_failure;
  } catch (const std::exception& e) {
    std::cerr << "saltation: error: " << e.what() << "\n";
    return exit_code::bad_input;
  }
  return exit_code::ok;
}
