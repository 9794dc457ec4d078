// dbc_gen: writes the wheel protocol's DBC (generated from signal_table.h) to a file or stdout;
// --json writes the table itself, for tests that compare the DBC as an outside parser reads it.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cstring>
#include <fstream>
#include <iostream>

#include "adcs/common/cli_parse.h"
#include "adcs/wheel/protocol/dbc.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace {

// The signal table as JSON: one entry per message instance (wheel k at base id + k), named and
// with the nodes the DBC gives it, each signal with its position, scaling, range and unit.
// Every signal is little endian (signal_spec.h).
std::string TableJson() {
  using adcs::wheel::kMessages;
  using adcs::wheel::Sender;
  nlohmann::json messages = nlohmann::json::array();
  for (const adcs::wheel::MessageSpec* msg : kMessages) {
    for (int k = 0; k < msg->instances; ++k) {
      nlohmann::json signals = nlohmann::json::array();
      for (const adcs::wheel::SignalSpec& s : msg->signals) {
        signals.push_back({{"name", s.name}, {"start_bit", s.start_bit},
                           {"length_bits", s.length_bits}, {"little_endian", true},
                           {"is_signed", s.is_signed}, {"scale", s.scale}, {"offset", s.offset},
                           {"min", s.min}, {"max", s.max}, {"unit", s.unit}});
      }
      const bool bridge = msg->sender == Sender::kBridge;
      nlohmann::json receivers = nlohmann::json::array();
      if (!bridge) {
        receivers.push_back("Bridge");
      } else if (msg->instances == 1) {
        for (int w = 0; w < adcs::wheel::kWheelCount; ++w) receivers.push_back(fmt::format("Wheel{}", w));
      } else {
        receivers.push_back(fmt::format("Wheel{}", k));
      }
      messages.push_back(
          {{"message", msg->name}, {"instance", k},
           {"name", msg->instances == 1 ? std::string{msg->name} : fmt::format("{}_W{}", msg->name, k)},
           {"id", msg->base_id + static_cast<unsigned>(k)}, {"dlc", msg->dlc},
           {"sender", bridge ? std::string{"Bridge"} : fmt::format("Wheel{}", k)},
           {"receivers", receivers}, {"cycle_time_ms", msg->cycle_time_ms}, {"signals", signals}});
    }
  }
  return nlohmann::json{{"wheels", adcs::wheel::kWheelCount}, {"messages", messages}}.dump(2) + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Generate deploy/can/adcs_wheels.dbc from the wheel CAN signal table"};
  std::string output{"-"};
  app.add_option("-o,--output", output, "Output file, '-' for stdout")->capture_default_str();
  bool markdown{false};
  app.add_flag("--markdown", markdown, "Write the signal table as Markdown instead of DBC");
  bool json{false};
  app.add_flag("--json", json, "Write the signal table as JSON instead of DBC")->excludes("--markdown");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  const std::string dbc = json       ? TableJson()
                          : markdown ? adcs::wheel::GenerateMarkdownTable()
                                     : adcs::wheel::GenerateDbc();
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
