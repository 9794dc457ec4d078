#pragma once
/// @file
/// Command-line parsing for every adcs-hil program: like CLI11_PARSE, but a usage error (an
/// unknown option, a bad value) exits with kExitUsage, the code each program documents for a
/// command line or file it cannot use, instead of CLI11's own 105..115. --help exits 0.

#include <CLI/CLI.hpp>

namespace adcs::cli {

inline constexpr int kExitUsage = 1;

/// Parses; returns -1 to go on, else the code to exit with (CLI11 printed the message).
inline int Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }
}

}  // namespace adcs::cli
