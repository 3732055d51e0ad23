#include "formats/detail/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <limits>
#include <string>
#include <system_error>

#include "formats/input_error.h"

namespace kine::formats::detail {

namespace {

std::string errnoText(int error) { return std::error_code(error, std::generic_category()).message(); }

}  // namespace

std::string fileKind(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "something that is not a regular file";
}

std::uint64_t maxInputBytes() {
  const char* env = std::getenv("KINE_MAX_INPUT_BYTES");
  if (env == nullptr || *env == '\0') return kDefaultMaxInputBytes;
  const std::string value = env;
  std::uint64_t bytes = 0;
  bool ok = true;
  for (const char c : value) {
    if (c < '0' || c > '9' || bytes > (std::numeric_limits<std::uint64_t>::max() - 9) / 10) {
      ok = false;
      break;
    }
    bytes = bytes * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (!ok || bytes == 0) {
    throw InputError("KINE_MAX_INPUT_BYTES: expected a whole number of bytes, at least 1, found '" +
                     printable(value.substr(0, 40)) + "'");
  }
  return bytes;
}

std::string readText(const std::string& path) {
  const std::uint64_t cap = maxInputBytes();
  // stat first so that devices are never opened (opening one can have effects); the fstat of
  // the opened descriptor below is what counts.
  struct stat before {};
  if (::stat(path.c_str(), &before) == 0 && !S_ISREG(before.st_mode)) {
    throw InputError(path + ": expected a regular file, found " + fileKind(before.st_mode));
  }
  // O_NONBLOCK: a FIFO swapped in after the stat must not block the open.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputError(path + ": cannot open the file (" + errnoText(errno) + ")");
  const FileDescriptor closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path + ": cannot read the file (" + errnoText(errno) + ")");
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": expected a regular file, found " + fileKind(st.st_mode));
  const auto tooLarge = [&](std::uint64_t bytes) {
    return InputError(path + ": expected a file of at most " + std::to_string(cap) + " bytes (KINE_MAX_INPUT_BYTES), found " +
                      std::to_string(bytes) + " bytes");
  };
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > cap) throw tooLarge(size);

  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read the file (" + errnoText(errno) + ")");
    }
    if (text.size() + static_cast<std::uint64_t>(n) > cap) throw tooLarge(text.size() + static_cast<std::uint64_t>(n));  // it grew
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

std::string position(const std::string& text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

std::string printable(std::string_view s) {
  std::string out;
  static const char* hex = "0123456789abcdef";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      out += "\\u00";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace kine::formats::detail
