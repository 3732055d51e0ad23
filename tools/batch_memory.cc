#include "tools/batch_memory.h"

#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#include <malloc.h>

namespace {

// Plain integers: no constructor, so they are usable from the first allocation of a thread on.
// A block freed on another thread than the one that took it lowers that thread's level: levels
// are signed, and only differences on one thread are reported.
thread_local std::int64_t threadHeapLevel = 0;
thread_local std::int64_t threadHeapPeak = 0;
thread_local std::int64_t threadHeapStart = 0;

void* allocate(std::size_t size, bool nothrow) {
  void* p = std::malloc(size == 0 ? 1 : size);
  while (p == nullptr) {
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) {
      if (nothrow) return nullptr;
      throw std::bad_alloc();
    }
    handler();
    p = std::malloc(size == 0 ? 1 : size);
  }
  threadHeapLevel += static_cast<std::int64_t>(malloc_usable_size(p));
  if (threadHeapLevel > threadHeapPeak) threadHeapPeak = threadHeapLevel;
  return p;
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  threadHeapLevel -= static_cast<std::int64_t>(malloc_usable_size(p));
  std::free(p);
}

}  // namespace

// The replaceable global allocation functions (the aligned ones keep the library's own, which
// are not counted: nothing on a job's path asks for extended alignment).
void* operator new(std::size_t size) { return allocate(size, false); }
void* operator new[](std::size_t size) { return allocate(size, false); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size, true); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size, true); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }

namespace kine::cli {

void startHeapPeak() {
  threadHeapStart = threadHeapLevel;
  threadHeapPeak = threadHeapLevel;
}

std::int64_t heapPeakBytes() { return threadHeapPeak - threadHeapStart; }

std::int64_t processPeakRssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;  // "VmHWM:   12345 kB"
  }
  return 0;
}

}  // namespace kine::cli
