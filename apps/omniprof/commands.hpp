// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Each subcommand registers itself on the CLI11 app; main() runs the chosen one.
#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

namespace omniprof::cli {

/// Set by a subcommand's registration: what to run when it is selected. Returns the exit status.
using Action = std::function<int()>;

void register_design(CLI::App& app, Action& action);
void register_extract(CLI::App& app, Action& action);
void register_bench(CLI::App& app, Action& action);
void register_capture(CLI::App& app, Action& action);
void register_simulate(CLI::App& app, Action& action);
void register_process(CLI::App& app, Action& action);
void register_process_many(CLI::App& app, Action& action);
void register_evaluate(CLI::App& app, Action& action);
void register_view(CLI::App& app, Action& action);
void register_calibrate(CLI::App& app, Action& action);
void register_measure(CLI::App& app, Action& action);
void register_serve(CLI::App& app, Action& action);

/// Prints one JSON object on stdout (docs/cli.md).
inline void print_json(const nlohmann::json& doc) { std::cout << doc.dump(2) << '\n'; }

}  // namespace omniprof::cli
