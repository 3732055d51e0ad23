// The kine command line: each subcommand registers its options on the CLI11 app and returns
// the function that runs it. Exit status: 0 success, 1 the job failed, 2 bad usage or input.
#pragma once

#include <functional>
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace kine::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;

// An output that cannot be written (a folder that cannot be made, a file that cannot be
// renamed into place): bad input from the user's side, exit 2.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Runner addSkeletonCommand(CLI::App& app);
Runner addLearnCommand(CLI::App& app);
Runner addDemoCommand(CLI::App& app);
Runner addReproduceCommand(CLI::App& app);

}  // namespace kine::cli
