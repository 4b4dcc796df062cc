// A parameter file written by a firmware with another row layout (an older release, with
// fewer rows and version 1) is refused as another layout, never read row by row into the
// wrong places and never taken for a truncated file.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware/unit/parameters/crc32.hpp"
#include "firmware/unit/parameters/parameter_blob.hpp"

namespace {

using namespace servopneu::fw::unit;

// A well-formed blob of `rows` rows under `version`, with a valid CRC.
std::vector<std::uint8_t> blob_of_layout(std::uint16_t version, std::uint16_t rows) {
  std::vector<std::uint8_t> bytes(4 + 2 + 2 + 4 * std::size_t{rows} + 4, 0);
  for (std::size_t i = 0; i < 4; ++i) bytes[i] = kBlobMagic[i];
  detail::put_be16(bytes.data() + 4, version);
  detail::put_be16(bytes.data() + 6, rows);
  const std::uint32_t crc = crc32(bytes.data(), bytes.size() - 4);
  detail::put_be16(bytes.data() + bytes.size() - 4, static_cast<std::uint16_t>(crc >> 16));
  detail::put_be16(bytes.data() + bytes.size() - 2, static_cast<std::uint16_t>(crc));
  return bytes;
}

TEST(ParameterBlobLayout, AnOlderLayoutIsRefusedAsAnotherVersion) {
  constexpr auto rows = static_cast<std::uint16_t>(kParameterCount<float>);
  UnitParameters<float> params{};
  const UnitParameters<float> before = params;
  const auto older = blob_of_layout(kParameterLayoutVersion - 1, rows - 38);
  EXPECT_EQ(deserialize_parameters(older.data(), older.size(), params), BlobStatus::bad_version);
  const auto same_rows_other_version = blob_of_layout(kParameterLayoutVersion - 1, rows);
  EXPECT_EQ(deserialize_parameters(same_rows_other_version.data(), same_rows_other_version.size(),
                                   params),
            BlobStatus::bad_version);
  EXPECT_EQ(params.unit.max_velocity_um_s, before.unit.max_velocity_um_s);
}

TEST(ParameterBlobLayout, TheCurrentLayoutRoundTrips) {
  UnitParameters<float> params{};
  std::uint8_t bytes[kParameterBlobSize<float>];
  ASSERT_EQ(serialize_parameters(params, bytes, sizeof bytes), sizeof bytes);
  EXPECT_EQ(detail::get_be16(bytes + 4), kParameterLayoutVersion);
  EXPECT_EQ(deserialize_parameters(bytes, sizeof bytes, params), BlobStatus::ok);
}

}  // namespace
