// SPDX-License-Identifier: BSD-3-Clause
// The `omniprof` program: thin subcommands over the libraries.
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"OmniProf: driver and SDK for the catadioptric laser profilometer", "omniprof"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("omniprof ") + omniprof::version_string);
  // Every source scheme this program links: replay:, sim:, aravis:.
  omniprof::register_replay_source();
  omniprof::register_sim_source();
  omniprof::register_aravis_source();
  omniprof::cli::Action action;
  omniprof::cli::register_design(app, action);
  omniprof::cli::register_extract(app, action);
  omniprof::cli::register_bench(app, action);
  omniprof::cli::register_capture(app, action);
  omniprof::cli::register_simulate(app, action);
  omniprof::cli::register_process(app, action);
  omniprof::cli::register_process_many(app, action);
  omniprof::cli::register_evaluate(app, action);
  omniprof::cli::register_view(app, action);
  omniprof::cli::register_calibrate(app, action);
  omniprof::cli::register_measure(app, action);
  omniprof::cli::register_serve(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "omniprof: error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  }
  try {
    return action();
  } catch (const omniprof::Error& e) {
    std::cerr << "omniprof: error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "omniprof: internal error: " << e.what() << '\n';
    return 2;
  }
}
