#pragma once
// The host's ParameterStore: one file, replaced atomically (write a temporary file with a
// unique name in the same directory, fsync it, rename it over the old one, fsync the
// directory), so that a crash at any point leaves either the complete old set or the
// complete new one. A torn or damaged file is caught by the blob's CRC when loaded.
//
// Only a regular file is read: a FIFO or a device as the store would block the reading
// thread (and with it start-up or shutdown) forever, so it is refused without waiting.
// The temporary file is created exclusively (mkstemp), so a file or symlink planted under
// a predictable name is never followed or overwritten.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include "firmware/unit/parameters/parameter_blob.hpp"
#include "firmware/unit/parameters/parameter_store.hpp"

namespace servopneu::io::modbus {

class FileParameterStore final : public fw::unit::ParameterStore {
 public:
  // Why the last load() returned false.
  enum class LoadError : std::uint8_t { none, missing, not_regular, too_long, read_failed };

  explicit FileParameterStore(std::string path) : path_(std::move(path)) {}

  bool load(std::uint8_t* buffer, std::size_t capacity, std::size_t& size) override;
  bool save(const std::uint8_t* data, std::size_t size) override;

  const std::string& path() const { return path_; }
  // The last load()'s outcome and, when it failed, why, as a sentence naming the file.
  LoadError last_load_error() const;
  std::string last_load_message() const;
  // Temporary files are named this prefix and six unique characters.
  std::string temporary_prefix() const { return path_ + ".tmp-"; }
  // Deletes the temporary files that saves interrupted by a crash or a kill left behind
  // (the prefix and six characters; a directory of that name is left alone). Called at
  // boot, when no save of this unit can be under way; returns how many were deleted.
  std::size_t remove_stale_temporaries();

 private:
  bool fail_load(LoadError error, std::string message);

  std::string path_;
  mutable std::mutex status_mutex_;  // load() runs on the persistence worker's thread
  LoadError load_error_ = LoadError::none;
  std::string load_message_;
};

// Start-up with a parameter file: what happened, as one line for the log.
struct BootLoad {
  enum class Outcome : std::uint8_t {
    loaded,   // the stored set is in force
    missing,  // no file yet: the unit's current set stays, saving creates the file
    damaged,  // a file that holds no valid set: current set stays, the unit is in 0x6320
    refused,  // not a regular file or unreadable: the caller should not start
  };
  Outcome outcome = Outcome::missing;
  std::string message;
};

namespace detail {
inline const char* blob_problem(fw::unit::BlobStatus status) {
  switch (status) {
    case fw::unit::BlobStatus::ok:
      return "valid";
    case fw::unit::BlobStatus::too_short:
      return "wrong length";
    case fw::unit::BlobStatus::bad_magic:
      return "not a servopneu parameter file";
    case fw::unit::BlobStatus::bad_crc:
      return "CRC mismatch (damaged)";
    case fw::unit::BlobStatus::bad_version:
      return "another parameter layout version";
    case fw::unit::BlobStatus::bad_value:
      return "a value outside its allowed range";
    case fw::unit::BlobStatus::unknown_object:
      return "a record of an address this unit has no parameter object at";
  }
  return "invalid";
}

// A blob of another layout: which one, and what to do. Layout 2 stored the values in the
// order of the old holding map (110 + 2k); the objects have other addresses since layout 3,
// so its values are not guessed into the new ones.
inline std::string version_problem(std::uint16_t layout) {
  return "parameter layout " + std::to_string(layout) + ", this unit reads layout " +
         std::to_string(fw::unit::kParameterLayoutVersion) +
         (layout == 2 ? " (layout 2 was saved before the parameters moved to their blocks "
                        "at 1000+, docs/plc.md): set the parameters again and save (holding "
                        "100 = 1), or delete the file to start from the defaults"
                      : ": delete the file or save a new set (holding 100 = 1)");
}
}  // namespace detail

// Loads `store` into `unit` at boot. A file that is there but holds no valid set is never
// taken for "no file": the unit judges the bytes read (all of them, so trailing bytes
// make a wrong length) and raises its parameter error, and the message says why.
template <typename Unit>
BootLoad load_at_boot(FileParameterStore& store, Unit& unit) {
  constexpr std::size_t kBlobSize = Unit::kBlobSize;
  // Room for more than a blob, so that trailing bytes are seen rather than cut off.
  std::uint8_t bytes[2 * kBlobSize];
  std::size_t size = 0;
  const std::string& path = store.path();
  const std::size_t stale = store.remove_stale_temporaries();
  if (stale > 0)
    std::fprintf(stderr, "servopneu: %s: deleted %zu temporary file(s) of interrupted saves\n",
                 path.c_str(), stale);
  const std::string fault =
      ": the current parameters stay in force and the unit is in fault "
      "0x6320 (parameter error) until a valid set is applied";
  if (!store.load(bytes, sizeof bytes, size)) {
    switch (store.last_load_error()) {
      case FileParameterStore::LoadError::missing:
        return {BootLoad::Outcome::missing,
                path + ": no parameter file yet, using the scenario's (holding 100 = 1 saves)"};
      case FileParameterStore::LoadError::too_long:
        unit.load_parameter_blob(bytes, sizeof bytes);  // a wrong length: the unit's fault
        return {BootLoad::Outcome::damaged, store.last_load_message() + fault};
      default:
        return {BootLoad::Outcome::refused, store.last_load_message()};
    }
  }
  auto scratch = unit.parameters();
  const fw::unit::BlobStatus status = fw::unit::deserialize_parameters(bytes, size, scratch);
  if (unit.load_parameter_blob(bytes, size))
    return {BootLoad::Outcome::loaded, "parameters loaded from " + path};
  std::string why = detail::blob_problem(status);
  if (status == fw::unit::BlobStatus::bad_version)
    why = detail::version_problem(fw::unit::blob_layout(bytes, size));
  if (status == fw::unit::BlobStatus::too_short)
    why += " (" + std::to_string(size) + " bytes, a parameter set has " +
           std::to_string(kBlobSize) + ")";
  return {BootLoad::Outcome::damaged, path + ": " + why + fault};
}

}  // namespace servopneu::io::modbus
