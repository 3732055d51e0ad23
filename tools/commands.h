// The kine command line: each subcommand registers its options on the CLI11 app and returns
// the function that runs it. Exit status: 0 success, 1 the job failed, 2 bad usage or input.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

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
Runner addExportCommand(CLI::App& app);
Runner addInspectCommand(CLI::App& app);
Runner addRetargetCommand(CLI::App& app);

}  // namespace kine::cli

namespace kine {
class Skeleton;
struct RoleMap;
}

namespace kine::cli {

// "  joint -> role" lines and the joints left over, for `kine inspect --roles`.
std::string describeRoles(const Skeleton& skeleton, const RoleMap& roles);

}  // namespace kine::cli

namespace kine::formats {
struct LoadedAction;
}

namespace kine::cli {

// Bakes a loaded action and writes it in `format` (bvh ...) to `out`; returns a one-line
// summary of the bake. Throws std::invalid_argument for a bad format or options.
std::string exportAction(const formats::LoadedAction& action, const std::string& format, const std::string& out, float fps,
                         const std::string& names, const std::string& units, const std::string& order);

}  // namespace kine::cli
