#include "sim/prefault.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

namespace servopneu::sim {

void prefault_for_writing(const void* begin, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  // Whole pages inside the range only: madvise takes page-aligned addresses, and a page
  // shared with other data is present already or faults in once.
  const auto first = (reinterpret_cast<std::uintptr_t>(begin) + page - 1) / page * page;
  const auto last = (reinterpret_cast<std::uintptr_t>(begin) + bytes) / page * page;
  if (last > first) {
    (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE);
  }
#else
  (void)begin;
  (void)bytes;
#endif
}

}  // namespace servopneu::sim
