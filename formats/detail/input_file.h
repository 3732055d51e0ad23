// Reading a user's file safely, for every reader (BVH, glTF, JSON): regular files only, at
// most KINE_MAX_INPUT_BYTES, never blocking; and turning byte offsets into "line:column".
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace kine::formats::detail {

inline constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t{2} << 30;  // 2 GiB
// The size cap on input files: KINE_MAX_INPUT_BYTES (a whole number of bytes, at least 1) or
// the default. Throws InputError when the variable is set to anything else.
std::uint64_t maxInputBytes();

// The whole file. Only regular files are read (a symlink counts as its target): a FIFO, a
// device, a directory or a socket is an InputError naming what it is, as is a file larger than
// maxInputBytes(). The checks are made on the opened descriptor, so nothing can swap the file
// between the check and the read, and opening never blocks (a FIFO without a writer).
std::string readText(const std::string& path);                              // throws InputError
// What a file of this st_mode is, for a message: "a directory", "a FIFO", "a symbolic link"
// (from lstat or fstatat without following), "a character device", ...
std::string fileKind(mode_t mode);
// An open descriptor, closed when it goes (-1: none).
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};
std::string position(const std::string& text, std::size_t offset);          // "line:column", 1-based
// `s` with control characters written as \u00XX, so a message from a file stays on one line.
std::string printable(std::string_view s);

}  // namespace kine::formats::detail
