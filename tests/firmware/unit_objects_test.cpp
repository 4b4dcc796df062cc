// The PLC objects (holding 0-16) and the input objects (status, health, signals, fault
// history) walked as the dictionary describes them: each one at its address, in its
// block, without overlaps or holes, under a name of its own, and the addresses pinned by
// the golden list tests/firmware/object_addresses.txt.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/dictionary/address_blocks.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

namespace dict = servopneu::fw::dictionary;
namespace unit = servopneu::fw::unit;
using servopneu::test::UnitBench;
using unit::ModbusException;

std::vector<dict::ObjectInfo> input_objects() {
  std::vector<dict::ObjectInfo> out;
  unit::detail::for_each_input_object<float>([&](const dict::ObjectInfo& o) { out.push_back(o); });
  return out;
}

std::vector<dict::ObjectInfo> plc_objects() {
  std::vector<dict::ObjectInfo> out;
  for (const auto& row : unit::kPlcObjects) out.push_back(row.object);
  return out;
}

TEST(UnitObjects, InputObjectsFillTheirBlocksWithoutHolesOrOverlaps) {
  for (const dict::AddressBlock* block : unit::detail::kServedInputBlocks) {
    const std::uint32_t end = unit::detail::used_end<float>(*block);
    std::vector<int> owners(end - block->first, 0);
    for (const auto& o : input_objects()) {
      EXPECT_EQ(o.space, dict::RegisterSpace::input) << o.name;
      EXPECT_EQ(o.access, dict::Access::read_only) << o.name;
      if (!dict::contains(*block, o.address)) continue;
      for (std::uint16_t r = 0; r < dict::register_count(o.type); ++r) {
        ASSERT_LT(o.address + r, end) << o.name;
        ++owners[o.address + r - block->first];
      }
    }
    for (std::size_t i = 0; i < owners.size(); ++i) {
      EXPECT_EQ(owners[i], 1) << block->name << ": input " << block->first + i
                              << (owners[i] == 0 ? " is a hole" : " belongs to two objects");
    }
  }
  // Every input object lies in a block the unit serves.
  for (const auto& o : input_objects()) {
    bool served = false;
    for (const dict::AddressBlock* block : unit::detail::kServedInputBlocks)
      served |= dict::contains(*block, o.address);
    EXPECT_TRUE(served) << o.name << " at input " << o.address;
  }
}

TEST(UnitObjects, NamesAreUnique) {
  std::set<std::string> seen;
  std::vector<dict::ObjectInfo> all = input_objects();
  for (const auto& o : plc_objects()) all.push_back(o);
  for (const auto& o : all) {
    EXPECT_TRUE(seen.insert(o.name).second) << "two objects named " << o.name;
    EXPECT_NE(o.doc[0], '\0') << o.name << " has no doc";
  }
}

TEST(UnitObjects, TheInterfaceAddressesKeepTheirObjects) {
  // Holding 0-16 and input 0-13 / 100-117 are the PLC interface's and never move.
  const auto plc = plc_objects();
  ASSERT_EQ(plc.front().address, 0);
  EXPECT_EQ(plc.back().address + dict::register_count(plc.back().type),
            unit::regs::kHoldingPlcCount);
  EXPECT_EQ(unit::detail::used_end<float>(dict::input::kPlcStatus), 14u);
  EXPECT_EQ(unit::detail::used_end<float>(dict::input::kHealth), 118u);
}

// Each input object reads at its own address as its value encoded by its type; the
// snapshot signals by the getter the trace and the page use, a few checked by hand.
TEST(UnitObjects, EveryInputObjectIsReadAtItsAddress) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.move(150'000'000);
  b.run_ms(100);
  const auto& s = b.unit.snapshot();
  for (const auto& o : input_objects()) {
    std::uint16_t r[2] = {};
    ASSERT_EQ(unit::read_input(b.unit, o.address, dict::register_count(o.type), r),
              ModbusException::none)
        << o.name;
  }
  for (const auto& signal : unit::kSignals<float>) {
    std::uint16_t got[2] = {};
    std::uint16_t want[2] = {};
    const auto& o = signal.object;
    ASSERT_EQ(unit::read_input(b.unit, o.address, dict::register_count(o.type), got),
              ModbusException::none);
    unit::detail::put_object(o.type, signal.get(s), want);
    EXPECT_EQ(got[0], want[0]) << o.name;
    EXPECT_EQ(got[1], want[1]) << o.name;
  }
  std::uint16_t r[2] = {};
  ASSERT_EQ(unit::read_input(b.unit, 0, 1, r), ModbusException::none);
  EXPECT_EQ(r[0], s.statusword);
  ASSERT_EQ(unit::read_input(b.unit, 2, 2, r), ModbusException::none);
  EXPECT_EQ(unit::get_i32(r), s.position_nm);
  ASSERT_EQ(unit::read_input(b.unit, 116, 2, r), ModbusException::none);
  EXPECT_EQ(unit::get_i32(r), 150'000'000);
  for (const auto& signal : unit::kSignals<float>) {
    if (std::string(signal.object.name) != "y_est_m") continue;
    ASSERT_EQ(unit::read_input(b.unit, signal.object.address, 2, r), ModbusException::none);
    EXPECT_EQ(unit::get_f32(r), s.y_est_m);
    EXPECT_GT(s.y_est_m, 0.105f);  // on its way from 100 mm to 150 mm
  }
}

TEST(UnitObjects, ReadsBeyondABlocksObjectsAreRefused) {
  UnitBench<> b;
  b.run_ms(4);
  std::uint16_t r[125] = {};
  for (const dict::AddressBlock* block : unit::detail::kServedInputBlocks) {
    const auto end = static_cast<std::uint16_t>(unit::detail::used_end<float>(*block));
    const auto size = static_cast<std::uint16_t>(end - block->first);
    EXPECT_EQ(unit::read_input(b.unit, block->first, size, r), ModbusException::none)
        << block->name;
    EXPECT_EQ(unit::read_input(b.unit, block->first, static_cast<std::uint16_t>(size + 1), r),
              ModbusException::illegal_data_address)
        << block->name;
    EXPECT_EQ(unit::read_input(b.unit, end, 1, r), ModbusException::illegal_data_address)
        << block->name;
  }
}

TEST(UnitObjects, PlcObjectsDefaultAndRangeAsDescribed) {
  UnitBench<> b;
  for (const auto& row : unit::kPlcObjects) {
    const auto& o = row.object;
    EXPECT_EQ(o.space, dict::RegisterSpace::holding);
    std::uint16_t r[2] = {};
    const auto n = dict::register_count(o.type);
    ASSERT_EQ(unit::read_holding(b.unit, o.address, n, r), ModbusException::none) << o.name;
    EXPECT_EQ(unit::detail::get_object(o.type, r), o.default_value) << o.name;
    // One beyond the range, where the type can carry it, is refused and changes nothing.
    const double type_max = n == 1
                                ? (o.type == dict::ObjectType::i16 ? 32767.0 : 65535.0)
                                : (o.type == dict::ObjectType::i32 ? 2147483647.0 : 4294967295.0);
    if (o.max < type_max) {
      unit::detail::put_object(o.type, o.max + 1, r);
      EXPECT_EQ(unit::write_holding(b.unit, o.address, n, r), ModbusException::illegal_data_value)
          << o.name;
    }
    unit::detail::put_object(o.type, o.max, r);
    EXPECT_EQ(unit::write_holding(b.unit, o.address, n, r), ModbusException::none) << o.name;
    EXPECT_EQ(row.get(b.unit.plc()), o.max) << o.name;
  }
}

// The golden list: a moved, renamed or dropped object fails here; a new one must be added.
std::string golden_path() {
  const std::string here = __FILE__;  // .../tests/firmware/unit_objects_test.cpp
  return here.substr(0, here.rfind("unit_objects_test.cpp")) + "object_addresses.txt";
}

std::string line_of(const dict::ObjectInfo& o) {
  return std::string(o.space == dict::RegisterSpace::holding ? "holding" : "input") + " " +
         std::to_string(o.address) + " " + o.name;
}

// The lines this test owns: every input object and the holding plc block.
bool owned(const std::string& line) {
  std::istringstream in(line);
  std::string space;
  unsigned address = 0;
  in >> space >> address;
  return space == "input" ||
         (space == "holding" && dict::contains(dict::holding::kPlcObjects, address));
}

TEST(UnitObjects, AddressesMatchTheGoldenList) {
  std::ifstream file(golden_path());
  ASSERT_TRUE(file) << golden_path() << " not found";
  std::set<std::string> golden;
  for (std::string line; std::getline(file, line);) {
    if (!line.empty() && line[0] != '#' && owned(line)) golden.insert(line);
  }
  std::set<std::string> now;
  for (const auto& o : plc_objects()) now.insert(line_of(o));
  for (const auto& o : input_objects()) now.insert(line_of(o));
  for (const auto& line : now) {
    EXPECT_TRUE(golden.count(line)) << "not in the golden list (moved, renamed or new): " << line;
  }
  for (const auto& line : golden) {
    EXPECT_TRUE(now.count(line)) << "in the golden list but gone from the dictionary: " << line;
  }
}

}  // namespace
