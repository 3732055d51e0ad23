// Small JSON files for the tests of the character and scene readers: written to a temporary
// folder, and tables of malformed files whose "@" marks where the error must point.
#pragma once

#include <unistd.h>

#include <fstream>
#include <functional>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "formats/input_error.h"

namespace kine::formats::test {

inline std::string write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "kine-" + std::to_string(::getpid()) + "-" + name;  // runs in parallel do not share files
  std::ofstream(path) << text;
  return path;
}

inline std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A malformed file, written with "@" where the error must point (the "@" is removed).
struct BadFile {
  const char* name;
  std::string text;
  std::string message;  // what follows "file:line:column: "
};

// "line:column" of the "@", counted here, independently of the reader.
inline std::string markedPosition(const std::string& text) {
  int line = 1, column = 1;
  for (const char c : text.substr(0, text.find('@'))) {
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

inline void expectErrors(const char* reader, const std::function<void(const std::string&)>& read, std::span<const BadFile> cases) {
  for (const BadFile& c : cases) {
    ASSERT_NE(c.text.find('@'), std::string::npos) << c.name;
    std::string text = c.text;
    text.erase(text.find('@'), 1);
    const std::string path = write(std::string(reader) + "-" + c.name + ".json", text);
    const std::string message = error([&] { read(path); });
    EXPECT_EQ(message, path + ":" + markedPosition(c.text) + ": " + c.message) << c.name;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name;
  }
}

}  // namespace kine::formats::test
