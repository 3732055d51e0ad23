#include "formats/detail/gltf_image.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>

#include "formats/detail/input_file.h"
#include "formats/input_error.h"

// stb_image compiled into this file only (static functions), for PNG and JPEG from memory.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_NO_HDR
#define STBI_NO_LINEAR
#define STBI_MAX_DIMENSIONS 16384
#include <stb_image.h>

namespace kine::formats::detail {

bool decodeImageRgba8(const unsigned char* bytes, int size, int& width, int& height, std::vector<unsigned char>& rgba) {
  rgba.clear();
  width = height = 0;
  if (!bytes || size <= 0) return false;
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, size, &w, &h, &channels)) return false;
  if (w <= 0 || h <= 0 || static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > kMaxImagePixels) return false;
  unsigned char* pixels = stbi_load_from_memory(bytes, size, &w, &h, &channels, 4);
  if (!pixels) return false;
  if (w > 0 && h > 0 && static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) <= kMaxImagePixels) {
    rgba.assign(pixels, pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    width = w;
    height = h;
  }
  stbi_image_free(pixels);
  return !rgba.empty();
}

std::string decodableImageType(const std::string& bytes) {
  static const std::string kPng("\x89PNG\r\n\x1a\n", 8), kJpeg("\xff\xd8\xff", 3);
  const bool png = bytes.compare(0, kPng.size(), kPng) == 0, jpeg = bytes.compare(0, kJpeg.size(), kJpeg) == 0;
  if ((!png && !jpeg) || bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) return "";
  int w = 0, h = 0;
  std::vector<unsigned char> rgba;
  if (!decodeImageRgba8(reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<int>(bytes.size()), w, h, rgba)) return "";
  return png ? "image/png" : "image/jpeg";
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

}  // namespace kine::formats::detail
