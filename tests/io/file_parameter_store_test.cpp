// The host's parameter file: atomic replacement, what survives a crash mid-write, a
// corrupted file, and save/load through holding register 100 and the gateway.
#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <vector>

#include "io/modbus/file_parameter_store.hpp"
#include "io/modbus/unit_gateway.hpp"
#include "tests/firmware/unit_test_bench.hpp"
#include "tests/io/temp_dir.hpp"

namespace {

using servopneu::io::modbus::FileParameterStore;
using servopneu::io::modbus::UnitGateway;
using namespace servopneu::fw::unit;
namespace fs = std::filesystem;

using servopneu::test::TempDir;

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// No temporary file of the store is left beside it.
bool no_temporary_left(const FileParameterStore& store) {
  const std::string prefix = fs::path(store.temporary_prefix()).filename().string();
  for (const auto& entry : fs::directory_iterator(fs::path(store.path()).parent_path()))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) return false;
  return true;
}

std::vector<std::uint8_t> blob_of(const UnitParameters<float>& p) {
  std::vector<std::uint8_t> blob(kParameterBlobSize<float>);
  serialize_parameters(p, blob.data(), blob.size());
  return blob;
}

TEST(FileParameterStore, SaveThenLoad) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  std::uint8_t buf[16];
  std::size_t n = 0;
  EXPECT_FALSE(store.load(buf, sizeof buf, n));  // nothing stored yet
  const std::uint8_t data[] = {1, 2, 3, 4, 5};
  ASSERT_TRUE(store.save(data, sizeof data));
  ASSERT_TRUE(store.load(buf, sizeof buf, n));
  ASSERT_EQ(n, sizeof data);
  EXPECT_EQ(std::vector<std::uint8_t>(buf, buf + n), std::vector<std::uint8_t>(data, data + 5));
  EXPECT_TRUE(no_temporary_left(store));
  // A file longer than the caller's buffer is refused, not truncated.
  std::uint8_t small[3];
  EXPECT_FALSE(store.load(small, sizeof small, n));
}

TEST(FileParameterStore, ACrashMidWriteLeavesTheOldSetIntact) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  UnitParameters<float> old_set{};
  old_set.unit.max_velocity_um_s = 111'111;
  const auto old_blob = blob_of(old_set);
  ASSERT_TRUE(store.save(old_blob.data(), old_blob.size()));
  // A crash after writing half of the new temporary file: the rename never happened.
  UnitParameters<float> new_set{};
  new_set.unit.max_velocity_um_s = 222'222;
  const auto new_blob = blob_of(new_set);
  {
    std::ofstream tmp(store.temporary_prefix() + "crash1", std::ios::binary);
    tmp.write(reinterpret_cast<const char*>(new_blob.data()),
              static_cast<std::streamsize>(new_blob.size() / 2));
  }
  servopneu::test::UnitBench<> b;
  ASSERT_TRUE(b.unit.load_parameters(store));
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 111'111u);
  // The next save replaces the set (a crashed save's temporary file is never read).
  ASSERT_TRUE(store.save(new_blob.data(), new_blob.size()));
  EXPECT_EQ(read_file(store.path()), new_blob);
}

TEST(FileParameterStore, CorruptedFileRaisesParameterErrorAndKeepsDefaults) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  UnitParameters<float> p{};
  p.unit.max_velocity_um_s = 150'000;
  auto blob = blob_of(p);
  blob[blob.size() / 2] ^= 0xFF;
  {
    std::ofstream f(store.path(), std::ios::binary);
    f.write(reinterpret_cast<const char*>(blob.data()), static_cast<std::streamsize>(blob.size()));
  }
  servopneu::test::UnitBench<> b;
  EXPECT_FALSE(b.unit.load_parameters(store));
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 300'000u);  // defaults kept
  b.run_ms(10);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::parameter_error);
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);
  // A truncated file too.
  {
    std::ofstream f(store.path(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(blob.data()), 10);
  }
  servopneu::test::UnitBench<> c;
  EXPECT_FALSE(c.unit.load_parameters(store));
}

// Holding 100 = 1 (save) and 2 (load) run on the gateway's worker thread, the tick only
// copies; the status register reports pending, then done.
TEST(UnitGateway, SaveAndLoadThroughRegister100) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  UnitGateway<float> gateway(&store);
  servopneu::test::UnitBench<> b;
  auto tick_until_idle = [&] {
    for (int i = 0; i < 500; ++i) {
      b.tick();
      gateway.on_tick(b.unit);
      if (b.unit.parameter_command_status() == param_status::idle_ok) return true;
      if (b.unit.parameter_command_status() & param_status::failed) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  };
  const std::uint16_t vmax = parameter_named("max_velocity")->address;
  ASSERT_EQ(b.write32(vmax, 123'000), ModbusException::none);
  ASSERT_EQ(b.write(regs::kHoldingParamCommand, {1}), ModbusException::none);
  EXPECT_EQ(b.unit.parameter_command_status(), param_status::pending | 1);
  ASSERT_TRUE(tick_until_idle());
  EXPECT_TRUE(fs::exists(store.path()));
  ASSERT_EQ(b.write32(vmax, 50'000), ModbusException::none);
  ASSERT_EQ(b.write(regs::kHoldingParamCommand, {2}), ModbusException::none);
  ASSERT_TRUE(tick_until_idle());
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 123'000u);
  // Without a store the command fails visibly.
  UnitGateway<float> no_store(nullptr);
  ASSERT_EQ(b.write(regs::kHoldingParamCommand, {1}), ModbusException::none);
  b.tick();
  no_store.on_tick(b.unit);
  EXPECT_EQ(b.unit.parameter_command_status(), param_status::failed | 1);
}

TEST(UnitGateway, PublishesTheSnapshot) {
  UnitGateway<float> gateway;
  servopneu::test::UnitBench<> b;
  UnitSnapshot<float> s;
  EXPECT_FALSE(gateway.latest_snapshot(s));
  b.tick();
  gateway.on_tick(b.unit);
  ASSERT_TRUE(gateway.latest_snapshot(s));
  EXPECT_EQ(s.cycle, b.unit.snapshot().cycle);
}

}  // namespace
