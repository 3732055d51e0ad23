// What every writer of an output throws when it cannot write: "cannot write PATH: reason" (a
// full disk, a missing folder, no permission, a folder that cannot be made, a file that cannot
// be renamed into place). Bad input from the user's side: the CLI prints it and exits 2, as
// for an InputError (formats/input_error.h).
#pragma once

#include <stdexcept>

namespace kine::formats {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kine::formats
