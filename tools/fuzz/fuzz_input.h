// What every fuzz target shares: a scratch file to hand a reader that takes a path, and the
// rule the readers promise (DESIGN.md section 4: input never crashes or aborts): a reader
// may reject its input only with formats::InputError or std::invalid_argument. Any other
// exception escaping is reported as a finding (abort), like a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace kine::fuzz {

// Writes `data` to a file named "input<extension>" in a folder of this process's own under
// /dev/shm (or $TMPDIR), replacing the previous input, and returns its path. The folder
// holds nothing else, so relative URIs in a glTF resolve to nothing of ours.
std::string writeScratchInput(const std::uint8_t* data, std::size_t size, const std::string& extension);

// Runs `read`, swallowing the two exceptions a reader may throw for bad input; any other
// exception prints its type and message and aborts, so libFuzzer saves the input.
template <class Read>
void expectCleanRejection(Read&& read);

[[noreturn]] void reportEscapedException(const char* type, const char* what);

}  // namespace kine::fuzz

#include <exception>
#include <new>
#include <stdexcept>
#include <typeinfo>

#include "formats/input_error.h"

template <class Read>
void kine::fuzz::expectCleanRejection(Read&& read) {
  try {
    read();
  } catch (const kine::formats::InputError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    reportEscapedException(typeid(e).name(), e.what());
  } catch (...) {
    reportEscapedException("a non-std exception", "");
  }
}
