// The command-line conventions of every swarm binary (README "Exit codes"):
// `--help` prints the options on stdout and exits 0, `--version` prints
// "PROGRAM VERSION (commit HASH)" and exits 0, and a bad argument (unknown
// option, missing or malformed value) prints one line on stderr,
// "PROGRAM: WHAT (see PROGRAM --help)", and exits kBadInput (2), where CLI11
// itself would print two lines and exit with its own codes (105-116).
// Header-only over CLI11; link swarm_common.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <optional>
#include <string>

#include "common/exit_codes.hpp"
#include "common/number_text.hpp"
#include "common/version.hpp"

namespace swarm::cli {

/// Adds --version to `app`.
inline void add_version(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", version_line(program), "print the version and the commit it was built from, and exit");
}

/// A number option's bounds, inclusive: NaN, infinities, negatives where lo >= 0
/// and huge values are refused with the value and the range ("--lease: value
/// 'nan': out of range [0.01, 600]"), where CLI::Range would let NaN through.
inline CLI::Validator in_range(double lo, double hi) {
  std::ostringstream desc;
  desc << "[" << lo << ", " << hi << "]";
  const std::string range = desc.str();
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = number_from_text(text);
        if (!v) return "value '" + text + "': not a number";
        if (!std::isfinite(*v) || *v < lo || *v > hi) return "value '" + text + "': out of range " + range;
        return std::string();
      },
      range);
}

/// The one line printed for a parse error.
inline std::string error_line(const std::string& program, const CLI::Error& e) {
  std::string what = e.what();
  for (char& c : what) {
    if (c == '\n') c = ' ';
  }
  return program + ": " + what + " (see " + program + " --help)";
}

/// Parses argv. Returns nothing when the program is to go on; otherwise the exit
/// code: 0 after --help or --version (printed on stdout), kBadInput after one
/// line on stderr.
inline std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, const std::string& program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    app.exit(e);
    return exit_code::kOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << error_line(program, e) << "\n";
    return exit_code::kBadInput;
  }
  return std::nullopt;
}

}  // namespace swarm::cli
