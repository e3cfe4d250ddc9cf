// SPDX-License-Identifier: BSD-3-Clause
// The `omniprof` program: thin subcommands over the libraries.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "number_option.hpp"
#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/version.hpp"
#include "usage_error.hpp"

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
  omniprof::cli::number_syntax_checks(app);
  const std::vector<std::string> args(argv + 1, argv + argc);
  const bool json = omniprof::cli::wants_json(args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    omniprof::cli::print_error(omniprof::cli::usage_error(app, e, args), "error", json);
    std::cerr << "Run with --help for more information.\n";
    return 2;
  }
  try {
    return action();
  } catch (const omniprof::ConfigError& e) {
    omniprof::cli::print_error({e.what(), e.key()}, "error", json);
    return 1;
  } catch (const omniprof::Error& e) {
    omniprof::cli::print_error({e.what(), {}}, "error", json);
    return 1;
  } catch (const std::exception& e) {
    omniprof::cli::print_error({e.what(), {}}, "internal error", json);
    return 2;
  }
}
