// kine: learn character actions and write them for mocap tools, engines and 3ds Max.
#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "formats/input_error.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"kine: learned character actions on a Biped-compatible skeleton", "kine"};
  app.set_version_flag("--version", std::string("kine ") + KINE_VERSION);
  app.require_subcommand(1);
  const std::vector<std::pair<std::string, kine::cli::Runner>> commands = {
      {"skeleton", kine::cli::addSkeletonCommand(app)},
      {"learn", kine::cli::addLearnCommand(app)},
      {"reproduce", kine::cli::addReproduceCommand(app)},
      {"export", kine::cli::addExportCommand(app)},
      {"inspect", kine::cli::addInspectCommand(app)},
      {"retarget", kine::cli::addRetargetCommand(app)},
      {"demo", kine::cli::addDemoCommand(app)},
  };

  std::string known;
  bool isKnown = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    isKnown = isKnown || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !isKnown) {
    std::cerr << "kine: unknown command '" << argv[1] << "': expected one of " << known << " (see kine --help)\n";
    return kine::cli::kExitBadInput;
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
    std::cerr << where << ": " << e.what() << " (see " << where << " --help)\n";
    return kine::cli::kExitBadInput;
  }
  try {
    for (const auto& [name, run] : commands) {
      if (app.got_subcommand(name)) {
        where = "kine " + name;
        return run();
      }
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << where << ": " << e.what() << "\n";
    return kine::cli::kExitBadInput;
  } catch (const kine::formats::InputError& e) {
    std::cerr << where << ": " << e.what() << "\n";
    return kine::cli::kExitBadInput;
  } catch (const kine::cli::OutputError& e) {
    std::cerr << where << ": " << e.what() << "\n";
    return kine::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << where << ": " << e.what() << "\n";
    return kine::cli::kExitFailed;
  }
  return kine::cli::kExitBadInput;
}
