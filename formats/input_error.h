// What every reader of a user file throws: its message is "file:line:column: expected X,
// found Y" (or "file: what" when no position applies). The CLI prints it and exits 2.
#pragma once

#include <stdexcept>
#include <string>

namespace kine::formats {

// A message as what() can carry it whole: a NUL (from a JSON "\u0000", a name in a binary
// file) would end the C string there, so it is written \u0000.
inline std::string withoutNul(const std::string& message) {
  if (message.find('\0') == std::string::npos) return message;
  std::string out;
  for (const char c : message) {
    if (c == '\0') out += "\\u0000";
    else out += c;
  }
  return out;
}

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(withoutNul(message)) {}
  explicit InputError(const char* message) : std::runtime_error(message) {}
};

}  // namespace kine::formats
