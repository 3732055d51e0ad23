// The kine command line: each subcommand registers its options on the CLI11 app and returns
// the function that runs it. Exit status: 0 success, 1 the job failed, 2 bad usage or input.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "formats/output_error.h"

namespace kine::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;

// An output that cannot be written (a folder that cannot be made, a file that cannot be
// renamed into place): bad input from the user's side, exit 2. One type for every writer.
using formats::OutputError;

// Ranges of number options, checked on the text before CLI11 converts it (so that "-1" never
// wraps into an unsigned and "300000000" never overflows an int), before any work starts.
// CLI11 prefixes the option: "--variants: expected an integer from 1 to 1000, got 300000000".
inline CLI::Validator integerIn(long long min, long long max) {
  const std::string range = "an integer from " + std::to_string(min) + " to " + std::to_string(max);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc() && end == text.data() + text.size() && v >= min && v <= max) return "";
        return "expected " + range + ", got " + text;
      },
      std::to_string(min) + ".." + std::to_string(max));
}

// A seed: any integer from 0 to 2^64 - 1, without a sign.
inline CLI::Validator unsigned64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc() && end == text.data() + text.size()) return "";
        return "expected an integer from 0 to 18446744073709551615, got " + text;
      },
      "0..2^64-1");
}

// A finite number between min and max, each end included or not; `what` says what it is
// ("frames per second").
inline CLI::Validator numberIn(double min, double max, bool min_included, bool max_included, const std::string& what) {
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  const std::string interval = (min_included ? "[" : "(") + text(min) + ", " + text(max) + (max_included ? "]" : ")");
  return CLI::Validator(
      [min, max, min_included, max_included, what, interval](std::string& value) -> std::string {
        double v = 0;
        const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
        if (ec == std::errc() && end == value.data() + value.size() && std::isfinite(v) && (min_included ? v >= min : v > min) &&
            (max_included ? v <= max : v < max)) {
          return "";
        }
        return "expected " + what + " in " + interval + ", got " + value;
      },
      interval);
}

Runner addSkeletonCommand(CLI::App& app);
Runner addLearnCommand(CLI::App& app);
Runner addDemoCommand(CLI::App& app);
Runner addRenderCommand(CLI::App& app);
Runner addSceneCommand(CLI::App& app);
Runner addReproduceCommand(CLI::App& app);
Runner addExportCommand(CLI::App& app);
Runner addConvertCommand(CLI::App& app);
Runner addInspectCommand(CLI::App& app);
Runner addRetargetCommand(CLI::App& app);
Runner addViewCommand(CLI::App& app);
Runner addBatchCommand(CLI::App& app);
Runner addCrowdCommand(CLI::App& app);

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
namespace kine {
class MotionClip;
struct Scene;
}

namespace kine::cli {

// A baked action in its scene file's room (the start's position and heading): the clip's root
// moved rigidly, and the scene; as they are when the scene gives no start. kine export and
// kine convert write the room's frame; render, view, retarget and crowd work in the character's.
MotionClip inRoom(const formats::LoadedAction& action, const MotionClip& clip);
Scene roomScene(const formats::LoadedAction& action);

// Bakes a loaded action and writes it in `format` (bvh ...) to `out` (in the room's frame);
// returns a one-line summary of the bake. Throws std::invalid_argument for a bad format or options.
std::string exportAction(const formats::LoadedAction& action, const std::string& format, const std::string& out, float fps,
                         const std::string& names, const std::string& units, const std::string& order);

}  // namespace kine::cli

namespace kine {
struct ContactOptions;
class MotionClip;
}
namespace kine::learn {
struct BakeReport;
}

namespace kine::cli {

// The contact a baked door action promises: its hand on the knob from the touch until the door
// has swung open (none when the action never touches it).
ContactOptions knobContacts(const formats::LoadedAction& action, const MotionClip& baked, const learn::BakeReport& bake);

}  // namespace kine::cli
