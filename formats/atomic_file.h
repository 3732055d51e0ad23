// Writing output files so that nothing is ever half-written or destroyed: the bytes go to a
// temporary file in the target's folder, which is renamed over the target once complete.
// A symlink is followed (the file it points to is replaced, the link stays a link); a target
// that is not a regular file (a device such as /dev/null or /dev/full, a FIFO) is written
// through, never replaced by a regular file, and a failed write there is reported.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "formats/output_error.h"

namespace kine::formats {

// The file a write to `path` lands in: `path` with the symlinks of its last component
// followed (relative links from the link's folder, at most 40 of them). `path` itself when
// it is not a link or does not exist. Throws OutputError for a loop of links.
std::string resolveOutputPath(const std::string& path);

// True when `path` (links followed) exists and is neither a regular file nor a folder: a
// character or block device, a FIFO or a socket. Such outputs are written through.
bool isSpecialFile(const std::string& path);

// Throws OutputError on failure; a regular target is then untouched and no temporary file is
// left behind (a device or FIFO may have received part of the bytes).
void writeFileAtomically(const std::string& path, const std::string& contents);
// The same for contents produced by `write` into a stream (for outputs too large to build in
// memory first). Exceptions from `write` leave no file behind and propagate.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

struct FileContents {
  std::string path;
  std::string contents;
};
// Several files that belong together (a .gltf and its .bin): every temporary is written
// first, then all are renamed into place in the order given. On any failure none of the new
// files is left and the old ones are as they were (a rename that fails midway puts back the
// files already replaced). Every target must be a regular file or absent: a device or FIFO
// is refused with OutputError before anything is written.
void writeFilesAtomically(const std::vector<FileContents>& files);

}  // namespace kine::formats
