// The parameter file against what a hostile or careless environment puts at its path: a
// planted symlink under the temporary name, a FIFO instead of a file, trailing bytes.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <vector>

#include "io/modbus/file_parameter_store.hpp"
#include "io/modbus/persistence_worker.hpp"
#include "tests/firmware/unit_test_bench.hpp"
#include "tests/io/temp_dir.hpp"

namespace {

using servopneu::io::modbus::BootLoad;
using servopneu::io::modbus::FileParameterStore;
using servopneu::io::modbus::load_at_boot;
using servopneu::io::modbus::PersistenceWorker;
using namespace servopneu::fw::unit;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

using servopneu::test::TempDir;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::uint8_t> valid_blob() {
  UnitParameters<float> p{};
  p.unit.max_velocity_um_s = 150'000;
  std::vector<std::uint8_t> blob(kParameterBlobSize<float>);
  serialize_parameters(p, blob.data(), blob.size());
  return blob;
}

// Runs f on its own thread; if it is still blocked after a second, opens the FIFO for
// writing and closes it (the reader then sees end of file) so the test can end, and
// reports the block.
template <typename F>
bool finishes_without_blocking(const std::string& fifo, F f) {
  auto done = std::async(std::launch::async, f);
  if (done.wait_for(1s) == std::future_status::ready) return true;
  const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  if (fd >= 0) ::close(fd);
  done.wait();
  return false;
}

// The old temporary name, predictable: a symlink planted there must not be followed.
TEST(ParameterFileSafety, APlantedTemporarySymlinkIsNeitherFollowedNorOverwritten) {
  TempDir dir;
  const std::string victim = dir.file("victim.txt");
  { std::ofstream(victim) << "precious"; }
  FileParameterStore store(dir.file("params.bin"));
  fs::create_symlink(victim, store.path() + ".tmp");
  const auto blob = valid_blob();
  ASSERT_TRUE(store.save(blob.data(), blob.size()));
  EXPECT_EQ(read_text(victim), "precious");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(store.path())));
  EXPECT_EQ(read_text(store.path()), std::string(blob.begin(), blob.end()));
}

// A save killed between mkstemp and rename leaves params.bin.tmp-XXXXXX behind; the next
// boot deletes exactly those (a planted symlink itself, not its target), nothing else.
TEST(ParameterFileSafety, BootDeletesTheTemporariesOfInterruptedSaves) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  const std::string victim = dir.file("victim.txt");
  { std::ofstream(victim) << "precious"; }
  { std::ofstream(store.temporary_prefix() + "a1B2c3") << "half a blob"; }
  { std::ofstream(store.temporary_prefix() + "zzzzzz") << "another"; }
  fs::create_symlink(victim, store.temporary_prefix() + "s1s2s3");
  fs::create_directory(store.temporary_prefix() + "dir123");
  { std::ofstream(store.temporary_prefix() + "toolong7") << "not ours"; }
  { std::ofstream(dir.file("other.bin.tmp-abcdef")) << "another file's"; }
  const auto blob = valid_blob();
  write_bytes(store.path(), blob);
  servopneu::test::UnitBench<> b;
  EXPECT_EQ(load_at_boot(store, b.unit).outcome, BootLoad::Outcome::loaded);
  EXPECT_FALSE(fs::exists(fs::symlink_status(store.temporary_prefix() + "a1B2c3")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(store.temporary_prefix() + "zzzzzz")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(store.temporary_prefix() + "s1s2s3")));
  EXPECT_EQ(read_text(victim), "precious");
  EXPECT_TRUE(fs::is_directory(store.temporary_prefix() + "dir123"));
  EXPECT_TRUE(fs::exists(store.temporary_prefix() + "toolong7"));
  EXPECT_TRUE(fs::exists(dir.file("other.bin.tmp-abcdef")));
  EXPECT_EQ(read_text(store.path()), std::string(blob.begin(), blob.end()));
  EXPECT_EQ(store.remove_stale_temporaries(), 0u);
}

TEST(ParameterFileSafety, AFifoIsRefusedWithoutWaitingForAWriter) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  ASSERT_EQ(::mkfifo(store.path().c_str(), 0600), 0);
  bool loaded = true;
  ASSERT_TRUE(finishes_without_blocking(store.path(), [&] {
    std::uint8_t buf[64];
    std::size_t n = 0;
    loaded = store.load(buf, sizeof buf, n);
  }));
  EXPECT_FALSE(loaded);
  EXPECT_EQ(store.last_load_error(), FileParameterStore::LoadError::not_regular);
  EXPECT_NE(store.last_load_message().find("a FIFO"), std::string::npos)
      << store.last_load_message();
}

// At boot a FIFO is bad input (the caller refuses to start), never a silent default.
TEST(ParameterFileSafety, BootRefusesAFifo) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  ASSERT_EQ(::mkfifo(store.path().c_str(), 0600), 0);
  servopneu::test::UnitBench<> b;
  BootLoad boot;
  ASSERT_TRUE(finishes_without_blocking(store.path(), [&] { boot = load_at_boot(store, b.unit); }));
  EXPECT_EQ(boot.outcome, BootLoad::Outcome::refused);
  EXPECT_NE(boot.message.find(store.path()), std::string::npos) << boot.message;
}

// A load command (holding 100 = 2) on a FIFO at runtime: the worker must not hang, or
// shutdown (its destructor joins it) would hang with it.
TEST(ParameterFileSafety, ARuntimeLoadOfAFifoLetsTheWorkerStop) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  ASSERT_EQ(::mkfifo(store.path().c_str(), 0600), 0);
  bool result_ok = true;
  ASSERT_TRUE(finishes_without_blocking(store.path(), [&] {
    PersistenceWorker worker(store);
    ASSERT_TRUE(worker.try_post_load());
    PersistenceWorker::Result r;
    for (int i = 0; i < 200 && !worker.try_take_result(r); ++i) std::this_thread::sleep_for(5ms);
    result_ok = r.ok;
  }));
  EXPECT_FALSE(result_ok);
}

// A valid set followed by garbage is a damaged file, not "no file": the unit raises its
// parameter error and the message says what is wrong.
TEST(ParameterFileSafety, TrailingBytesAreADamagedFileWithTheReason) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  auto bytes = valid_blob();
  bytes.insert(bytes.end(), {'j', 'u', 'n', 'k'});
  write_bytes(store.path(), bytes);
  servopneu::test::UnitBench<> b;
  const BootLoad boot = load_at_boot(store, b.unit);
  EXPECT_EQ(boot.outcome, BootLoad::Outcome::damaged);
  EXPECT_NE(boot.message.find("wrong length"), std::string::npos) << boot.message;
  EXPECT_NE(boot.message.find("0x6320"), std::string::npos) << boot.message;
  b.run_ms(10);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::parameter_error);
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 300'000u);  // defaults kept
}

// Far longer than a set (and than the boot buffer): still damaged, still the fault.
TEST(ParameterFileSafety, AHugeFileIsDamagedNotIgnored) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  auto bytes = valid_blob();
  bytes.resize(100'000, 0xAA);
  write_bytes(store.path(), bytes);
  servopneu::test::UnitBench<> b;
  const BootLoad boot = load_at_boot(store, b.unit);
  EXPECT_EQ(boot.outcome, BootLoad::Outcome::damaged) << boot.message;
  b.run_ms(10);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::parameter_error);
}

TEST(ParameterFileSafety, BootNamesACrcMismatchAndAMissingFile) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  servopneu::test::UnitBench<> b;
  EXPECT_EQ(load_at_boot(store, b.unit).outcome, BootLoad::Outcome::missing);
  auto bytes = valid_blob();
  bytes[bytes.size() / 2] ^= 0xFF;
  write_bytes(store.path(), bytes);
  const BootLoad boot = load_at_boot(store, b.unit);
  EXPECT_EQ(boot.outcome, BootLoad::Outcome::damaged);
  EXPECT_NE(boot.message.find("CRC"), std::string::npos) << boot.message;
  write_bytes(store.path(), valid_blob());
  servopneu::test::UnitBench<> c;
  EXPECT_EQ(load_at_boot(store, c.unit).outcome, BootLoad::Outcome::loaded);
  EXPECT_EQ(c.unit.parameters().unit.max_velocity_um_s, 150'000u);
}

}  // namespace

namespace {

// A file saved before the parameters moved to their blocks (layout 2: values in the order
// of holding 110 + 2k) is refused with a message that names its layout and what to do.
TEST(ParameterFileSafety, ALayout2FileIsRefusedNamingItsLayout) {
  TempDir dir;
  FileParameterStore store(dir.file("params.bin"));
  std::vector<std::uint8_t> old(4 + 2 + 2 + 4 * 446 + 4, 0);
  for (std::size_t i = 0; i < 4; ++i) old[i] = kBlobMagic[i];
  detail::put_be16(old.data() + 4, 2);
  detail::put_be16(old.data() + 6, 446);
  const std::uint32_t crc = crc32(old.data(), old.size() - 4);
  detail::put_be16(old.data() + old.size() - 4, static_cast<std::uint16_t>(crc >> 16));
  detail::put_be16(old.data() + old.size() - 2, static_cast<std::uint16_t>(crc));
  write_bytes(store.path(), old);
  servopneu::test::UnitBench<> b;
  const auto before = b.unit.parameters().unit.max_velocity_um_s;
  const BootLoad boot = load_at_boot(store, b.unit);
  EXPECT_EQ(boot.outcome, BootLoad::Outcome::damaged);
  EXPECT_NE(boot.message.find("parameter layout 2"), std::string::npos) << boot.message;
  EXPECT_NE(boot.message.find("layout 3"), std::string::npos) << boot.message;
  EXPECT_NE(boot.message.find("save"), std::string::npos) << boot.message;
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, before);
}

}  // namespace
