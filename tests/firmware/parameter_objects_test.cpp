// The parameter objects walked as the dictionary describes them: every one reachable over
// the register map at its address (read, write its default back, write just outside its
// range -> 03 and nothing changes), in the blob under its address, in docs/plc.md, and its
// address pinned by the golden list tests/firmware/object_addresses.txt. Also the smc
// configuration selector: it writes its preset, and values of the same write override it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/unit/parameters/parameter_blob.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

namespace dict = servopneu::fw::dictionary;
namespace c = servopneu::fw::control;
using namespace servopneu::fw::unit;
using servopneu::test::UnitBench;

std::string source_file(const std::string& relative) {
  const std::string here = __FILE__;  // .../tests/firmware/parameter_objects_test.cpp
  std::ifstream in(here.substr(0, here.rfind("tests/firmware/")) + relative);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void encode_value(ParamType type, double value, std::uint16_t* regs) {
  if (type == ParamType::f32) {
    put_f32(regs, static_cast<float>(value));
  } else {
    put_i32(regs, static_cast<std::int32_t>(value));
  }
}

// A value just outside [min, max] that the object's type can carry, or NAN when none.
double just_beyond(ParamType type, double bound, double direction) {
  if (type == ParamType::i32) {
    const double v = bound + direction;
    return std::abs(v) <= 2147483647.0 ? v : NAN;
  }
  // The next float32 beyond the bound (the bound itself may round to either side of it).
  const float towards = direction > 0 ? INFINITY : -INFINITY;
  float f = std::nextafterf(static_cast<float>(bound), towards);
  if ((direction > 0 && f <= bound) || (direction < 0 && f >= bound))
    f = std::nextafterf(f, towards);
  return f;
}

TEST(ParameterObjects, EveryObjectIsReachableAtItsAddressAndRangeChecked) {
  UnitBench<> b;
  const UnitParameters<float> defaults{};
  for (const auto& d : kParameterTable<float>) {
    SCOPED_TRACE(d.name);
    std::uint16_t read[2] = {};
    ASSERT_EQ(read_holding(b.unit, d.address, 2, read), ModbusException::none);
    std::uint16_t expected[2];
    encode_parameter(d, defaults, expected);
    EXPECT_EQ(read[0], expected[0]);
    EXPECT_EQ(read[1], expected[1]);
    // Its default written back is accepted and changes nothing.
    EXPECT_EQ(write_holding(b.unit, d.address, 2, expected), ModbusException::none);
    EXPECT_EQ(d.get(b.unit.parameters()), d.get(defaults));
    // Just outside its range: 03, and nothing changes.
    for (const auto& [bound, direction] : {std::pair{d.max, 1.0}, std::pair{d.min, -1.0}}) {
      const double beyond = just_beyond(d.type, bound, direction);
      if (std::isnan(beyond)) continue;
      std::uint16_t regs[2];
      encode_value(d.type, beyond, regs);
      EXPECT_EQ(write_holding(b.unit, d.address, 2, regs), ModbusException::illegal_data_value)
          << beyond;
      EXPECT_EQ(d.get(b.unit.parameters()), d.get(defaults));
    }
  }
}

TEST(ParameterObjects, EveryObjectIsInTheBlobUnderItsAddress) {
  const UnitParameters<float> p{};
  std::uint8_t blob[kParameterBlobSize<float>];
  ASSERT_EQ(serialize_parameters(p, blob, sizeof blob), sizeof blob);
  std::set<std::uint16_t> in_blob;
  for (std::size_t r = 0; r < kParameterCount<float>; ++r)
    in_blob.insert(detail::get_be16(blob + kBlobHeaderSize + kBlobRecordSize * r));
  for (const auto& d : kParameterTable<float>) EXPECT_TRUE(in_blob.count(d.address)) << d.name;
}

TEST(ParameterObjects, EveryObjectIsInDocsPlcMd) {
  const std::string docs = source_file("docs/plc.md");
  ASSERT_FALSE(docs.empty());
  for (const auto& d : kParameterTable<float>) {
    const std::string row = "| " + std::to_string(d.address) + "-" + std::to_string(d.address + 1) +
                            " | `" + d.name + "` |";
    EXPECT_NE(docs.find(row), std::string::npos) << row;
  }
}

// The lines of the golden list this test owns: the holding parameter blocks (1000 and up).
bool parameter_line(const std::string& line) {
  std::istringstream in(line);
  std::string space;
  unsigned address = 0;
  in >> space >> address;
  return space == "holding" && address >= dict::holding::kUnit.first &&
         address <= dict::holding::kRecords.last;
}

TEST(ParameterObjects, AddressesMatchTheGoldenList) {
  std::set<std::string> golden;
  std::istringstream file(source_file("tests/firmware/object_addresses.txt"));
  for (std::string line; std::getline(file, line);)
    if (!line.empty() && line[0] != '#' && parameter_line(line)) golden.insert(line);
  ASSERT_FALSE(golden.empty()) << "tests/firmware/object_addresses.txt has no parameter lines";
  std::set<std::string> now;
  for (const auto& d : kParameterTable<float>)
    now.insert("holding " + std::to_string(d.address) + " " + d.name);
  for (const auto& line : now)
    EXPECT_TRUE(golden.count(line)) << "not in the golden list (moved, renamed or new): " << line;
  for (const auto& line : golden)
    EXPECT_TRUE(now.count(line)) << "in the golden list but gone from the dictionary: " << line;
}

TEST(ParameterObjects, ASmcConfigurationWritesItsPresetAndTheSameWriteOverridesIt) {
  UnitBench<> b;
  const std::uint16_t configuration = parameter_named("smc.configuration")->address;
  ASSERT_EQ(parameter_named("smc.surface.kind")->address, configuration + 2);
  // Fig. 13 alone: one line, double modified boundary layer, no acceleration correction.
  ASSERT_EQ(b.write32(configuration, static_cast<int>(c::SmcConfig::fig13)), ModbusException::none);
  const auto fig13 = c::smc_preset<float>(c::SmcConfig::fig13);
  EXPECT_EQ(b.unit.parameters().law.smc_configuration, c::SmcConfig::fig13);
  EXPECT_EQ(b.unit.parameters().law.smc.surface.kind, fig13.surface.kind);
  EXPECT_EQ(b.unit.parameters().law.smc.reaching.kind, fig13.reaching.kind);
  EXPECT_EQ(b.unit.parameters().law.smc.accel.enabled, fig13.accel.enabled);
  // Fig. 9/10 (two lines) with surface.kind = one line in the same write: the preset, then
  // the written value.
  std::uint16_t regs[4];
  put_i32(regs, static_cast<int>(c::SmcConfig::fig9_10));
  put_i32(regs + 2, static_cast<int>(c::SurfaceKind::one_line));
  ASSERT_EQ(write_holding(b.unit, configuration, 4, regs), ModbusException::none);
  const auto fig9_10 = c::smc_preset<float>(c::SmcConfig::fig9_10);
  EXPECT_EQ(b.unit.parameters().law.smc_configuration, c::SmcConfig::fig9_10);
  EXPECT_EQ(b.unit.parameters().law.smc.surface.kind, c::SurfaceKind::one_line);
  EXPECT_EQ(b.unit.parameters().law.smc.pulse.enabled, fig9_10.pulse.enabled);
  EXPECT_EQ(b.unit.parameters().law.smc.reaching.kind, fig9_10.reaching.kind);
  // An unknown configuration is refused and changes nothing.
  EXPECT_EQ(b.write32(configuration, static_cast<int>(c::kSmcConfigCount)),
            ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.parameters().law.smc_configuration, c::SmcConfig::fig9_10);
}

}  // namespace
