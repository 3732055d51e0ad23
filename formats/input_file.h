// Reading a user's file safely, for every reader (BVH, glTF, JSON, meshes) and every tool that
// reads a file: regular files only, at most KINE_MAX_INPUT_BYTES, never blocking; the one rule
// for the files a .gltf names; and turning byte offsets into "line:column" for messages.
// JSON files are read through formats/json_input.h, which stands on this.
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace kine::formats {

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
std::string lineColumn(const std::string& text, std::size_t offset);        // "line:column", 1-based
// `s` with control characters written as \u00XX, so a message from a file stays on one line.
std::string printable(std::string_view s);

// A relative URI's path as a file name: %XX decoded, as the glTF spec reads relative URIs.
std::string percentDecoded(const std::string& uri);

// The bytes of the file that `uri` (as written in the glTF at `gltf_path`: relative,
// percent-encoded) names. The rule, for buffers and images alike: no scheme, no absolute path,
// nothing outside the glTF's folder after `..` is resolved, no symbolic link at any part of
// the path inside that folder (each part is opened without following links, so nothing can be
// swapped in between a check and the read), a regular file at the end (never opened when it
// is a device or a FIFO), at most maxInputBytes(). The glTF's own folder is taken as given.
// Throws InputError "gltf_path: expected <what> 'uri' to name a regular file inside the
// glTF's folder, found ..."; `what` is "buffer 0's URI", "image 2's URI" and so on.
// `form` kDecoded: `uri` has been percent-decoded already (tinygltf's file callbacks get it so).
enum class UriForm { kPercentEncoded, kDecoded };
std::string readGltfExternalFile(const std::string& gltf_path, const std::string& uri, const std::string& what,
                                 UriForm form = UriForm::kPercentEncoded);

}  // namespace kine::formats
