// Writing output files so that nothing is ever half-written: the text goes to a temporary
// file beside the target, which is renamed over it once complete.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace kine::formats {

// Throws std::runtime_error("cannot write PATH: reason") on failure; the target is then
// untouched and no temporary file is left behind.
void writeFileAtomically(const std::string& path, const std::string& contents);
// The same for contents produced by `write` into a stream (for outputs too large to build in
// memory first). Exceptions from `write` leave no file behind and propagate.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace kine::formats
