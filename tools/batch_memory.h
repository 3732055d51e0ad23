// What a kine batch job costs in memory, measured per thread while several jobs run at once in
// one process: the kine binary counts, per thread, the bytes that operator new has handed out
// and not yet taken back (malloc_usable_size of each block), and keeps the highest count.
// A job's figure is its thread's peak above the level when the job began: the C++ heap the job
// itself held at most (its Q table, task, curves, text). It leaves out stacks, code, and memory
// from malloc() directly (none on a learning job's path). The process's own peak resident set
// (VmHWM) is said beside it.
#pragma once

#include <cstdint>

namespace kine::cli {

// Starts a measurement on the calling thread: its peak becomes its current level.
void startHeapPeak();
// Bytes above the level at startHeapPeak() that the calling thread held at most since.
std::int64_t heapPeakBytes();
// The process's peak resident set size in bytes (VmHWM of /proc/self/status); 0 if unknown.
std::int64_t processPeakRssBytes();

}  // namespace kine::cli
