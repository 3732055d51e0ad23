// kine: learn character actions and write them for mocap tools, engines and 3ds Max.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "formats/atomic_file.h"
#include "formats/input_error.h"
#include "formats/interrupt_cleanup.h"
#include "formats/output_error.h"
#include "formats/text.h"
#include "tools/commands.h"

namespace {

// Every error is exactly one line on stderr, whatever the message holds: libraries end
// theirs with blank lines (tinygltf) or list several on separate lines, and names from
// files or arguments may carry control characters. Lines are joined with "; ", other
// control characters are shown as \xNN, and the ends are trimmed.
std::string oneLine(const std::string& message) {
  std::string out;
  bool pendingBreak = false;
  for (const char c : message) {
    if (c == '\n' || c == '\r') {
      pendingBreak = true;
      continue;
    }
    if (pendingBreak) {
      while (!out.empty() && (out.back() == ' ' || out.back() == '\t')) out.pop_back();
      if (!out.empty() && out.back() != ';' && out.back() != ':') out += ';';
      if (!out.empty()) out += ' ';
      pendingBreak = false;
      if (c == ' ' || c == '\t') continue;
    }
    const auto u = static_cast<unsigned char>(c);
    if (c == '\t') {
      out += ' ';
    } else if (u < 0x20 || u == 0x7f) {
      static const char* const kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  const std::size_t begin = out.find_first_not_of(' ');
  if (begin == std::string::npos) return "";
  const std::size_t end = out.find_last_not_of(' ');
  return kine::formats::terminalText(out.substr(begin, end - begin + 1));  // and bytes that are not UTF-8
}

int fail(const std::string& where, const std::string& message, int status) {
  std::cerr << oneLine(where + ": " + message) << "\n";
  return status;
}

// The folder the chosen command writes in (its -o/--out: that folder, or the file's), for
// the temporaries an earlier, killed run left there; empty when there is none yet.
std::string outputFolder(const CLI::App& app) {
  const CLI::App* command = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : command->get_subcommands()) {
      command = sub;
      deeper = true;
      break;
    }
  }
  const CLI::Option* out = command == &app ? nullptr : command->get_option_no_throw("--out");
  if (!out) return "";
  const std::string value = out->count() > 0 && !out->results().empty() ? out->results().front() : out->get_default_str();
  if (value.empty()) return "";
  // A file (out/walk.glb) is written in its folder; a name without an extension is the folder
  // (kine learn --out runs/fk, convert -o glb/), nothing to clean until it exists.
  const std::filesystem::path path(value);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return value;
  if (!path.has_extension()) return "";
  return path.has_parent_path() ? path.parent_path().string() : ".";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kine: learned character actions on a Biped-compatible skeleton", "kine"};
  app.set_version_flag("--version", std::string("kine ") + KINE_VERSION);
  app.require_subcommand(1);
  const std::vector<std::pair<std::string, kine::cli::Runner>> commands = {
      {"skeleton", kine::cli::addSkeletonCommand(app)},
      {"learn", kine::cli::addLearnCommand(app)},
      {"reproduce", kine::cli::addReproduceCommand(app)},
      {"export", kine::cli::addExportCommand(app)},
      {"convert", kine::cli::addConvertCommand(app)},
      {"inspect", kine::cli::addInspectCommand(app)},
      {"retarget", kine::cli::addRetargetCommand(app)},
      {"render", kine::cli::addRenderCommand(app)},
      {"scene", kine::cli::addSceneCommand(app)},
      {"demo", kine::cli::addDemoCommand(app)},
      {"view", kine::cli::addViewCommand(app)},
      {"batch", kine::cli::addBatchCommand(app)},
      {"crowd", kine::cli::addCrowdCommand(app)},
  };

  std::string known;
  bool isKnown = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    isKnown = isKnown || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !isKnown) {
    return fail("kine", std::string("unknown command '") + argv[1] + "': expected one of " + known + " (see kine --help)",
                kine::cli::kExitBadInput);
  }
  std::string where = "kine";
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    for (const CLI::App* sub : app.get_subcommands()) where += " " + sub->get_name();
    return fail(where, std::string(e.what()) + " (see " + where + " --help)", kine::cli::kExitBadInput);
  }
  kine::formats::installInterruptCleanup();
  if (const std::string folder = outputFolder(app); !folder.empty()) kine::formats::removeStaleTemporaries(folder);
  try {
    for (const auto& [name, run] : commands) {
      if (app.got_subcommand(name)) {
        where = "kine " + name;
        return run();
      }
    }
  } catch (const std::invalid_argument& e) {
    return fail(where, e.what(), kine::cli::kExitBadInput);
  } catch (const kine::formats::InputError& e) {
    return fail(where, e.what(), kine::cli::kExitBadInput);
  } catch (const kine::formats::OutputError& e) {
    return fail(where, e.what(), kine::cli::kExitBadInput);
  } catch (const std::bad_alloc&) {
    return fail(where, "ran out of memory: the machine refused more (a smaller job, or more memory, or a higher ulimit -v)",
                kine::cli::kExitFailed);
  } catch (const std::exception& e) {
    return fail(where, e.what(), kine::cli::kExitFailed);
  }
  return kine::cli::kExitBadInput;
}
