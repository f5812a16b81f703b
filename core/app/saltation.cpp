// saltation: runs one scene file. `saltation --help` lists every scene key and the exit codes.
#include <CLI/CLI.hpp>

#include <omp.h>

#include <iostream>
#include <new>

#include "app/build_info.hpp"
#include "exit_codes.hpp"
#include "io/scene.hpp"
#include "run/interrupt.hpp"
#include "run/scene_run.hpp"
#include "thread_count.hpp"

int main(int argc, char** argv) {
  using namespace saltation;
  CLI::App app{"saltation: DEM of wind-blown sand. Runs one scene file (TOML) and writes its outputs."};
  std::string scene_file;
  RunOptions options;
  options.build = this_build();
  app.set_version_flag("--version", version_line("saltation", options.build));
  app.add_option("scene", scene_file, "scene file (TOML); the keys are listed below")->required();
  auto* resume = app.add_flag("--resume", options.resume, "continue from <output>/checkpoint.h5, bit for bit");
  app.add_flag("--overwrite", options.overwrite,
               "remove the outputs of an earlier run in [output] directory first (without it, a directory holding "
               "another scene's outputs or an unfinished run is refused)")
      ->excludes(resume);
  app.add_option("--stop-after-steps", options.stop_after_steps,
                 "stop with a checkpoint once this many steps are done, exit 3 (for tests of --resume)");
  app.footer("\nSIGTERM or SIGINT (Ctrl-C) stops the run with a checkpoint (exit 3); --resume continues it."
             "\n\nScene keys (section, key, type, default, meaning):\n" + scene_reference() + exit_codes_help(false));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_code::ok : exit_code::bad_input;  // --help and --version are ParseErrors too
  }
  omp_set_num_threads(default_thread_count());  // OpenMP alone would not read Slurm's count
  stop_on_signals();
  try {
    const Scene scene = read_scene_file(scene_file);
    return run_scene(scene, options).completed ? exit_code::ok : exit_code::interrupted;
  } catch (const std::bad_alloc&) {
    std::cerr << "saltation: error: out of memory\n";
    return exit_code::internal_error;
  } catch (const std::exception& e) {
    std::cerr << "saltation: error: " << e.what() << "\n";
    return exit_code_for(e);
  }
}
