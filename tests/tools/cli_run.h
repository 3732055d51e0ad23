// Running the kine executable from a test as a user would: exit status, stdout and stderr.
#pragma once

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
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

// A kine started in the background, to be interrupted as a user's Ctrl-C would: stdout and
// stderr go to files, read once it has ended.
class BackgroundKine {
 public:
  explicit BackgroundKine(const std::string& args) {
    static int starts = 0;
    const std::string stem = testing::TempDir() + "kine_bg_" + std::to_string(::getpid()) + "_" + std::to_string(++starts);
    out_file_ = stem + ".out";
    err_file_ = stem + ".err";
    const std::string command = "exec " + std::string(KINE_BINARY) + " " + args + " >" + out_file_ + " 2>" + err_file_;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  BackgroundKine(const BackgroundKine&) = delete;
  BackgroundKine& operator=(const BackgroundKine&) = delete;
  ~BackgroundKine() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    std::remove(out_file_.c_str());
    std::remove(err_file_.c_str());
  }

  bool running() {
    if (pid_ <= 0 || ended_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) ended_ = true;
    return !ended_;
  }
  // Polls `condition` until it holds while the process still runs (true), or the process
  // ends or `timeout_seconds` pass (false). A generous timeout: nothing is timed, only waited for.
  bool waitFor(const std::function<bool()>& condition, double timeout_seconds = 120.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (condition()) return running();
      if (!running()) return false;
      ::usleep(2000);
    }
    return false;
  }
  // Sends `signal` and waits for the end; the raw wait status.
  int interrupt(int signal = SIGINT) {
    if (running()) ::kill(pid_, signal);
    return wait();
  }
  int wait() {
    if (!ended_ && pid_ > 0 && ::waitpid(pid_, &status_, 0) == pid_) ended_ = true;
    return status_;
  }
  std::string out() const { return slurpFile(out_file_); }
  std::string err() const { return slurpFile(err_file_); }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool ended_ = false;
  std::string out_file_, err_file_;
};

}  // namespace kine_test
