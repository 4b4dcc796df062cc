#pragma once
// Memory about to be filled front to back (a trace's rows, the scenario key table) made
// present in one system call rather than one page fault per 4 KB page touched: on this
// project's virtual machines a fault costs some microseconds, and the rows of a 10 s run
// took 117 of them, a fifth of a `servopneu run`'s faults (perf, docs/twin.md). Only a hint:
// on a kernel without MADV_POPULATE_WRITE (before Linux 5.14) or any error nothing happens
// and the pages fault in as before.
#include <cstddef>

namespace servopneu::sim {

void prefault_for_writing(const void* begin, std::size_t bytes);

}  // namespace servopneu::sim
