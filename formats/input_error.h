// What every reader of a user file throws: its message is "file:line:column: expected X,
// found Y" (or "file: what" when no position applies). The CLI prints it and exits 2.
#pragma once

#include <stdexcept>

namespace kine::formats {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kine::formats
