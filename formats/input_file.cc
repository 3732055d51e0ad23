#include "formats/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "formats/input_error.h"

namespace kine::formats {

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

std::string lineColumn(const std::string& text, std::size_t offset) {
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

std::string percentDecoded(const std::string& s) {
  const auto hex = [](char c) {
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
  };
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string readGltfExternalFile(const std::string& gltf_path, const std::string& uri, const std::string& what, UriForm form) {
  const std::string shown = printable(uri.size() > 200 ? uri.substr(0, 200) + "..." : uri);
  const auto refuse = [&](const std::string& found) -> InputError {
    return InputError(gltf_path + ": expected " + what + " '" + shown + "' to name a regular file inside the glTF's folder, found " + found);
  };
  // A scheme ("file:", "http:"): the URI names no file of the folder.
  const std::size_t colon = uri.find(':');
  if (colon != std::string::npos && colon > 0 && uri.find_first_of("/?#") > colon &&
      std::all_of(uri.begin(), uri.begin() + static_cast<std::ptrdiff_t>(colon),
                  [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.'; })) {
    throw refuse("a URI with a scheme ('" + printable(uri.substr(0, colon)) + ":')");
  }
  const std::string decoded = form == UriForm::kDecoded ? uri : percentDecoded(uri);
  if (decoded.find('\0') != std::string::npos) throw refuse("a NUL byte in it");
  const std::filesystem::path rel = std::filesystem::path(decoded).lexically_normal();
  if (decoded.empty() || rel.empty() || rel == ".") throw refuse("an empty path");
  if (rel.is_absolute()) throw refuse("an absolute path");
  if (*rel.begin() == "..") throw refuse("a path that leaves the folder ('..')");
  std::vector<std::string> parts;
  for (const auto& part : rel) {
    if (!part.empty() && part != ".") parts.push_back(part.string());
  }
  if (parts.empty() || parts.back().empty()) throw refuse("a folder, not a file");

  std::string folder = std::filesystem::path(gltf_path).parent_path().string();
  if (folder.empty()) folder = ".";
  FileDescriptor dir{::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (dir.fd < 0) throw InputError(gltf_path + ": cannot open the glTF's folder " + folder + " (" + std::strerror(errno) + ")");
  std::string walked;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    walked += (walked.empty() ? "" : "/") + parts[k];
    struct stat st {};
    if (::fstatat(dir.fd, parts[k].c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
      throw refuse(errno == ENOENT ? "no '" + printable(walked) + "' there" : "'" + printable(walked) + "' that cannot be read (" + std::strerror(errno) + ")");
    }
    const bool last = k + 1 == parts.size();
    if (S_ISLNK(st.st_mode)) throw refuse("that '" + printable(walked) + "' is a symbolic link");
    if (!last && !S_ISDIR(st.st_mode)) throw refuse("that '" + printable(walked) + "' is not a folder");
    if (last && !S_ISREG(st.st_mode)) throw refuse("that '" + printable(walked) + "' is " + fileKind(st.st_mode));
    // O_NOFOLLOW: a link swapped in after the check is refused by the open itself; O_NONBLOCK:
    // a FIFO swapped in does not block it.
    const int flags = last ? O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC : O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC;
    const int fd = ::openat(dir.fd, parts[k].c_str(), flags);
    if (fd < 0) {
      throw refuse(errno == ELOOP ? "that '" + printable(walked) + "' is a symbolic link"
                                  : "'" + printable(walked) + "' that cannot be opened (" + std::strerror(errno) + ")");
    }
    ::close(dir.fd);
    dir.fd = fd;
  }
  struct stat st {};
  if (::fstat(dir.fd, &st) != 0 || !S_ISREG(st.st_mode)) throw refuse("that '" + printable(walked) + "' is not a regular file");
  const std::uint64_t cap = maxInputBytes();
  if (static_cast<std::uint64_t>(st.st_size) > cap) {
    throw refuse("a file of " + std::to_string(st.st_size) + " bytes, more than " + std::to_string(cap) + " (KINE_MAX_INPUT_BYTES)");
  }
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(dir.fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw refuse("'" + printable(walked) + "' that cannot be read (" + std::strerror(errno) + ")");
    }
    if (bytes.size() + static_cast<std::uint64_t>(n) > cap) throw refuse("a file that grew past " + std::to_string(cap) + " bytes (KINE_MAX_INPUT_BYTES)");
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace kine::formats
