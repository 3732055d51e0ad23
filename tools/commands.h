// The kine command line: each subcommand registers its options on the CLI11 app and returns
// the function that runs it. Exit status: 0 success, 1 the job failed, 2 bad usage or input.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace kine::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;

Runner addSkeletonCommand(CLI::App& app);

}  // namespace kine::cli
