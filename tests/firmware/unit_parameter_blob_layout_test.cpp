// The parameter blob's layouts: layout 3 is address-keyed, so a blob written before an
// object existed loads with that object's default (migration); a layout-2 file (values in
// the order of the old holding map 110 + 2k) is refused as another layout, never read into
// the objects that have those addresses now; a record of an unknown address or with an
// out-of-range value refuses the whole blob and changes nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware/unit/parameters/crc32.hpp"
#include "firmware/unit/parameters/parameter_blob.hpp"

namespace {

using namespace servopneu::fw::unit;

struct Record {
  std::uint16_t address;
  std::uint16_t regs[2];
};

void seal(std::vector<std::uint8_t>& bytes) {
  const std::uint32_t crc = crc32(bytes.data(), bytes.size() - 4);
  detail::put_be16(bytes.data() + bytes.size() - 4, static_cast<std::uint16_t>(crc >> 16));
  detail::put_be16(bytes.data() + bytes.size() - 2, static_cast<std::uint16_t>(crc));
}

// A well-formed layout-3 blob of exactly `records`, with a valid CRC.
std::vector<std::uint8_t> blob_of(const std::vector<Record>& records) {
  std::vector<std::uint8_t> bytes(parameter_blob_size(records.size()), 0);
  for (std::size_t i = 0; i < 4; ++i) bytes[i] = kBlobMagic[i];
  detail::put_be16(bytes.data() + 4, kParameterLayoutVersion);
  detail::put_be16(bytes.data() + 6, static_cast<std::uint16_t>(records.size()));
  for (std::size_t r = 0; r < records.size(); ++r) {
    std::uint8_t* at = bytes.data() + kBlobHeaderSize + kBlobRecordSize * r;
    detail::put_be16(at, records[r].address);
    detail::put_be16(at + 2, records[r].regs[0]);
    detail::put_be16(at + 4, records[r].regs[1]);
  }
  seal(bytes);
  return bytes;
}

Record record_i32(const char* name, std::int32_t value) {
  Record r{parameter_named(name)->address, {}};
  put_i32(r.regs, value);
  return r;
}

// A layout-2 file as the firmware before the object dictionary wrote it: "SPU1", 2, the
// row count, every row's two registers in row order, CRC.
std::vector<std::uint8_t> layout2_blob(std::uint16_t rows) {
  std::vector<std::uint8_t> bytes(4 + 2 + 2 + 4 * std::size_t{rows} + 4, 0);
  for (std::size_t i = 0; i < 4; ++i) bytes[i] = kBlobMagic[i];
  detail::put_be16(bytes.data() + 4, 2);
  detail::put_be16(bytes.data() + 6, rows);
  seal(bytes);
  return bytes;
}

TEST(ParameterBlobLayout, ALayout2FileIsRefusedAsAnotherLayoutAndNamed) {
  UnitParameters<float> params{};
  params.unit.max_velocity_um_s = 111'000;
  const auto old = layout2_blob(446);  // the last layout-2 firmware had 446 rows
  EXPECT_EQ(deserialize_parameters(old.data(), old.size(), params), BlobStatus::bad_version);
  EXPECT_EQ(blob_layout(old.data(), old.size()), 2);
  EXPECT_EQ(params.unit.max_velocity_um_s, 111'000u);  // nothing changed
}

TEST(ParameterBlobLayout, TheCurrentLayoutRoundTrips) {
  UnitParameters<float> params{};
  params.law.pid.gains.kp_per_m = 12.5f;
  params.law.smc_configuration = servopneu::fw::control::SmcConfig::fig13;
  std::uint8_t bytes[kParameterBlobSize<float>];
  ASSERT_EQ(serialize_parameters(params, bytes, sizeof bytes), sizeof bytes);
  EXPECT_EQ(detail::get_be16(bytes + 4), kParameterLayoutVersion);
  EXPECT_EQ(blob_layout(bytes, sizeof bytes), kParameterLayoutVersion);
  UnitParameters<float> loaded{};
  ASSERT_EQ(deserialize_parameters(bytes, sizeof bytes, loaded), BlobStatus::ok);
  EXPECT_EQ(loaded.law.pid.gains.kp_per_m, 12.5f);
  // The blob holds the values, not a selection to apply: loading the configuration does
  // not write its preset over the stored smc.* values.
  EXPECT_EQ(loaded.law.smc_configuration, servopneu::fw::control::SmcConfig::fig13);
  EXPECT_EQ(loaded.law.smc.reaching.kind, params.law.smc.reaching.kind);
}

TEST(ParameterBlobLayout, ABlobWithoutAnObjectLoadsItsDefault) {
  // As saved by a firmware that had only max_velocity and law_kind: every other object,
  // including those added since, takes its default, whatever the unit held before.
  const auto blob = blob_of({record_i32("max_velocity", 222'000), record_i32("law_kind", 1)});
  UnitParameters<float> params{};
  params.law.pid.gains.kp_per_m = 99.0f;
  params.unit.frozen_time_ms = 1234;
  ASSERT_EQ(deserialize_parameters(blob.data(), blob.size(), params), BlobStatus::ok);
  EXPECT_EQ(params.unit.max_velocity_um_s, 222'000u);
  EXPECT_EQ(params.law_kind, servopneu::fw::control::LawKind::pid);
  EXPECT_EQ(params.law.pid.gains.kp_per_m, UnitParameters<float>{}.law.pid.gains.kp_per_m);
  EXPECT_EQ(params.unit.frozen_time_ms, UnitParameters<float>{}.unit.frozen_time_ms);
}

TEST(ParameterBlobLayout, AnUnknownAddressOrAnOutOfRangeValueChangesNothing) {
  UnitParameters<float> params{};
  params.unit.max_velocity_um_s = 111'000;
  const auto expect_untouched = [&](const std::vector<std::uint8_t>& blob, BlobStatus status) {
    EXPECT_EQ(deserialize_parameters(blob.data(), blob.size(), params), status);
    EXPECT_EQ(params.unit.max_velocity_um_s, 111'000u);
  };
  Record unknown{1001, {0, 0}};  // the second register of sensor_kind: no object starts there
  expect_untouched(blob_of({record_i32("max_velocity", 5), unknown}), BlobStatus::unknown_object);
  expect_untouched(blob_of({record_i32("max_velocity", 5), Record{110, {0, 0}}}),
                   BlobStatus::unknown_object);  // the old map's first row
  expect_untouched(blob_of({record_i32("max_velocity", 0)}), BlobStatus::bad_value);  // min 1
  expect_untouched(blob_of({record_i32("law_kind", 8)}), BlobStatus::bad_value);
  expect_untouched(blob_of({record_i32("max_velocity", 5), record_i32("max_velocity", 6)}),
                   BlobStatus::bad_value);  // one record per object
  // A record count that does not match the length is a wrong length.
  auto truncated = blob_of({record_i32("max_velocity", 5)});
  truncated.pop_back();
  expect_untouched(truncated, BlobStatus::too_short);
}

}  // namespace
