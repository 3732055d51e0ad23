#include "tools/fuzz/fuzz_input.h"

#include <cxxabi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace kine::fuzz {

namespace {

namespace fs = std::filesystem;

// Made once and never freed (it must outlive the exit handler that removes it).
const fs::path& scratchFolder() {
  static const fs::path* folder = [] {
    std::error_code ec;
    const fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    auto* f = new fs::path(base / ("kine-fuzz-" + std::to_string(::getpid())));
    fs::create_directories(*f);
    return f;
  }();
  static const bool cleanup_registered = [] {
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(*folder, ignored);
    });
    return true;
  }();
  (void)cleanup_registered;
  return *folder;
}

}  // namespace

std::string writeScratchInput(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const fs::path path = scratchFolder() / ("input" + extension);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write the scratch input %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

void reportEscapedException(const char* type, const char* what) {
  int status = 0;
  char* readable = abi::__cxa_demangle(type, nullptr, nullptr, &status);
  std::fprintf(stderr, "fuzz: a reader let an exception other than InputError/invalid_argument escape: %s: %s\n",
               status == 0 && readable ? readable : type, what);
  std::free(readable);
  std::abort();
}

}  // namespace kine::fuzz
