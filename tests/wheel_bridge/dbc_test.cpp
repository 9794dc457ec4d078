#include "adcs/wheel/protocol/dbc.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {
namespace {

std::string ReadCommittedDbc() {
  std::ifstream file(ADCS_WHEELS_DBC_PATH, std::ios::binary);
  std::stringstream ss;
  ss << file.rdbuf();
  return ss.str();
}

TEST(DbcTest, CommittedFileMatchesTable) {
  // GIVEN the committed deploy/can/adcs_wheels.dbc WHEN the DBC is regenerated from the table
  // THEN both are identical byte for byte (regenerate with: dbc_gen -o deploy/can/adcs_wheels.dbc)
  const std::string committed = ReadCommittedDbc();
  ASSERT_FALSE(committed.empty()) << "cannot read " << ADCS_WHEELS_DBC_PATH;
  EXPECT_EQ(GenerateDbc(), committed);
}

struct ParsedSignal {
  int start{};
  int length{};
  bool is_signed{};
  double scale{}, offset{}, min{}, max{};
  std::string unit;
};

TEST(DbcTest, ParsedMessagesAndSignalsMatchTable) {
  // GIVEN the committed DBC parsed line by line (BO_ and SG_)
  std::istringstream in(ReadCommittedDbc());
  const std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) (\w+)$)");
  const std::regex sg(
      R"(^ SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([^,]+),([^)]+)\) \[([^|]+)\|([^\]]+)\] \"([^\"]*)\" [\w,]+$)");
  std::map<unsigned, std::map<std::string, ParsedSignal>> messages;
  std::map<unsigned, int> dlc;
  unsigned current = 0;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, bo)) {
      current = static_cast<unsigned>(std::stoul(m[1]));
      dlc[current] = std::stoi(m[3]);
      messages[current];
    } else if (std::regex_match(line, m, sg)) {
      messages[current][m[1]] = ParsedSignal{std::stoi(m[2]), std::stoi(m[3]), m[4] == "-",
                                             std::stod(m[5]), std::stod(m[6]), std::stod(m[7]),
                                             std::stod(m[8]), m[9]};
    } else {
      EXPECT_EQ(line.rfind(" SG_", 0), std::string::npos) << "unparsed signal line: " << line;
    }
  }
  // THEN every message instance of the table is there, with its DLC and exactly its signals
  std::size_t instances = 0;
  for (const MessageSpec* msg : kMessages) {
    for (unsigned k = 0; k < msg->instances; ++k, ++instances) {
      const unsigned id = msg->base_id + k;
      ASSERT_TRUE(messages.contains(id)) << msg->name << " instance " << k;
      EXPECT_EQ(dlc[id], msg->dlc);
      EXPECT_EQ(messages[id].size(), msg->signals.size()) << msg->name;
      for (const SignalSpec& s : msg->signals) {
        const auto it = messages[id].find(std::string{s.name});
        ASSERT_NE(it, messages[id].end()) << msg->name << "." << s.name;
        const ParsedSignal& p = it->second;
        EXPECT_EQ(p.start, s.start_bit) << s.name;
        EXPECT_EQ(p.length, s.length_bits) << s.name;
        EXPECT_EQ(p.is_signed, s.is_signed) << s.name;
        EXPECT_EQ(p.scale, s.scale) << s.name;
        EXPECT_EQ(p.offset, s.offset) << s.name;
        EXPECT_EQ(p.min, s.min) << s.name;
        EXPECT_EQ(p.max, s.max) << s.name;
        EXPECT_EQ(p.unit, s.unit) << s.name;
      }
    }
  }
  EXPECT_EQ(messages.size(), instances);
}

TEST(DbcTest, SignalsFitAndDoNotOverlap) {
  // GIVEN every message of the table THEN its signals lie inside 64 bits and do not overlap
  for (const MessageSpec* msg : kMessages) {
    std::uint64_t used = 0;
    for (const SignalSpec& s : msg->signals) {
      ASSERT_LE(s.start_bit + s.length_bits, 64) << msg->name << "." << s.name;
      const std::uint64_t bits = ((s.length_bits == 64 ? 0ULL : (1ULL << s.length_bits)) - 1ULL)
                                 << s.start_bit;
      EXPECT_EQ(used & bits, 0U) << msg->name << "." << s.name << " overlaps";
      used |= bits;
    }
  }
}

}  // namespace
}  // namespace adcs::wheel
