// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The program's error reports (docs/cli.md, "Exit status and errors"): `omniprof: error: ...`
// on stderr and, with --json, {"error": ..., "key": ...} on stdout.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace omniprof::cli {

/// What went wrong and the option or configuration key to fix (empty when none is known).
struct ErrorReport {
  std::string message;
  std::string key;
};

/// A usage error: an unknown subcommand or option among `args` (argv without the program)
/// with the nearest valid name ("unknown option '--ouput' of 'design'; did you mean
/// '--output'?"), otherwise CLI11's message with the option it names as the key.
ErrorReport usage_error(CLI::App& app, const CLI::ParseError& e, const std::vector<std::string>& args);

/// Prints `report` on stderr as `omniprof: <kind>: MESSAGE`, and with `json` also as one
/// JSON object on stdout, for scripts.
void print_error(const ErrorReport& report, const char* kind, bool json);

/// Whether `args` ask for JSON output (a --json before any "--").
bool wants_json(const std::vector<std::string>& args);

}  // namespace omniprof::cli
