// Running the kine executable from a test as a user would: exit status, stdout and stderr.
#pragma once

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace kine_test {

struct CommandResult {
  int status = -1;
  std::string out, err;
};

inline std::string slurpFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `args` after the binary, as a shell would split them.
inline CommandResult runKine(const std::string& args) {
  // One stderr file per call and process: ctest runs test cases in parallel processes.
  static int calls = 0;
  const std::string errFile = testing::TempDir() + "kine_cli_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(++calls) + ".txt";
  const std::string command = std::string(KINE_BINARY) + " " + args + " 2>" + errFile;
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = slurpFile(errFile);
  std::remove(errFile.c_str());
  return r;
}

}  // namespace kine_test
