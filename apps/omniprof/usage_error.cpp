// SPDX-License-Identifier: BSD-3-Clause
#include "usage_error.hpp"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>

#include "known_names.hpp"

namespace omniprof::cli {
namespace {

std::vector<CLI::App*> subcommands_of(CLI::App* app) {
  return app->get_subcommands([](CLI::App*) { return true; });
}

std::string path_of(const CLI::App* app) {
  std::string path;
  for (const CLI::App* a = app; a != nullptr && a->get_parent() != nullptr; a = a->get_parent())
    path = a->get_name() + (path.empty() ? "" : " " + path);
  return path.empty() ? "omniprof" : path;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& known,
                         std::string_view prefix) {
  const std::vector<std::string_view> names(known.begin(), known.end());
  const auto near = suggestion(name, names);
  return near ? fmt::format("; did you mean '{}{}'?", prefix, *near) : std::string();
}

std::optional<ErrorReport> unknown_option(CLI::App* app, const std::string& arg) {
  const std::string name = arg.substr(0, arg.find('='));
  if (app->get_option_no_throw(name) != nullptr) return std::nullopt;
  std::vector<std::string> known;
  for (const CLI::Option* opt : app->get_options())
    for (const std::string& l : opt->get_lnames()) known.push_back(l);
  return ErrorReport{fmt::format("unknown option '{}' of '{}'{}", name, path_of(app),
                                 did_you_mean(name.substr(2), known, "--")),
                     name};
}

// Walks the words the way CLI11 does, far enough to find the first name it does not know.
std::optional<ErrorReport> unknown_name(CLI::App& root, const std::vector<std::string>& args) {
  CLI::App* app = &root;
  for (const std::string& arg : args) {
    if (arg == "--") break;
    if (arg.rfind("--", 0) == 0) {
      if (auto report = unknown_option(app, arg)) return report;
      continue;
    }
    const std::vector<CLI::App*> subs = subcommands_of(app);
    if (arg.empty() || arg[0] == '-' || subs.empty()) continue;  // short options, values, positionals
    CLI::App* sub = nullptr;
    for (CLI::App* s : subs)
      if (s->check_name(arg)) sub = s;
    if (sub != nullptr) {
      app = sub;
      continue;
    }
    if (!app->get_options([](const CLI::Option* o) { return o->get_positional(); }).empty()) continue;
    std::vector<std::string> names;
    for (const CLI::App* s : subs) names.push_back(s->get_name());
    return ErrorReport{
        fmt::format("unknown subcommand '{}' of '{}'{}", arg, path_of(app), did_you_mean(arg, names, "")),
        arg};
  }
  return std::nullopt;
}

}  // namespace

ErrorReport usage_error(CLI::App& app, const CLI::ParseError& e, const std::vector<std::string>& args) {
  if (auto report = unknown_name(app, args)) return *report;
  // CLI11 starts its messages with the option they concern: "--width: ...", "--output is required".
  static const std::regex option(R"(^(--?[A-Za-z][A-Za-z0-9-]*)\b)");
  std::smatch m;
  const std::string message = e.what();
  return {message, std::regex_search(message, m, option) ? m[1].str() : std::string()};
}

void print_error(const ErrorReport& report, const char* kind, bool json) {
  std::cerr << "omniprof: " << kind << ": " << report.message << '\n';
  if (!json) return;
  const nlohmann::json doc = {{"error", report.message},
                              {"key", report.key.empty() ? nlohmann::json() : nlohmann::json(report.key)}};
  std::cout << doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

bool wants_json(const std::vector<std::string>& args) {
  for (const std::string& arg : args) {
    if (arg == "--") return false;
    if (arg == "--json") return true;
  }
  return false;
}

}  // namespace omniprof::cli
