// dbc_gen: writes the wheel protocol's DBC (generated from signal_table.h) to a file or stdout.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstring>
#include <fstream>
#include <iostream>

#include "adcs/common/cli_parse.h"
#include "adcs/wheel/protocol/dbc.h"

int main(int argc, char** argv) {
  CLI::App app{"Generate deploy/can/adcs_wheels.dbc from the wheel CAN signal table"};
  std::string output{"-"};
  app.add_option("-o,--output", output, "Output file, '-' for stdout")->capture_default_str();
  bool markdown{false};
  app.add_flag("--markdown", markdown, "Write the signal table as Markdown instead of DBC");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  const std::string dbc = markdown ? adcs::wheel::GenerateMarkdownTable() : adcs::wheel::GenerateDbc();
  if (output == "-") {
    std::cout << dbc;
    return 0;
  }
  std::ofstream file(output, std::ios::binary | std::ios::trunc);
  file << dbc;
  file.close();
  if (!file) {
    spdlog::error("dbc_gen: cannot write {}: {}", output, std::strerror(errno));
    return 1;
  }
  spdlog::info("dbc_gen: wrote {} ({} bytes)", output, dbc.size());
  return 0;
}
