// `kine reproduce`: the paper's three experiments with fixed seeds, our numbers beside theirs.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/curve.h"
#include "learn/door_scene.h"
#include "render/curve_plot.h"
#include "kine/biped.h"
#include "learn/trainer.h"
#include "learn/body_grid.h"
#include "learn/door_task.h"
#include "tools/commands.h"
#include "tools/learn_run.h"

namespace kine::cli {

namespace {
// Szarowicz et al. 2003, section Results (P4 1.5 GHz, 3ds Max). "~" marks approximate values.
struct PaperRow {
  const char* control;
  const char* states;
  int states_value;
  int actions_per_state;
  const char* epochs;
  int epochs_value;
  const char* length;
  double length_value;  // < 0: not given
  double seconds;
};
const PaperRow kPaper[] = {
    {"fk", "~12,000", 12000, 8, "~250", 250, "~5", 5, 30},
    {"ik", "<50,000", 50000, 8, "~800", 800, "6-7", 6.5, 90},
    {"fk6", ">2,000,000", 2000000, 12, "~1,500", 1500, "similar", -1, 80},
};

std::string thousands(long v) {
  std::string s = std::to_string(v), out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

struct ReproduceArgs {
  std::string out = "out/reproduce";
  std::uint64_t seed = 1;
  bool json = false;
};
}  // namespace

Runner addReproduceCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("reproduce", "Run the paper's fk, ik and fk6 experiments; our numbers beside the paper's");
  auto a = std::make_shared<ReproduceArgs>();
  cmd->add_option("--out", a->out, "Folder for the learning curves")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of every run, 0 to 2^64-1")->check(unsigned64())->capture_default_str();
  cmd->add_flag("--json", a->json, "Print the table as JSON");
  return [a]() {
    prepareOutputFolder(a->out);
    const Skeleton biped = makeBiped();
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    std::vector<learn::TrainingResult> results;
    std::vector<std::string> names;
    bool allSolved = true;
    for (const PaperRow& p : kPaper) {
      learn::DoorTaskOptions to;
      to.control = learn::parseControl(p.control);
      // The paper's body: its grid is the paper's (followBody changes nothing at 1.75 m).
      const learn::BodyGrid grid = learn::followBody(biped, to, learn::DoorSceneOptions{});
      const learn::DoorTask task(biped, grid.task, grid.scene);
      learn::TrainingOptions tr;
      tr.seed = a->seed;
      const learn::TrainingResult r = learn::train(task, withProgress(tr, std::string("kine reproduce ") + p.control));
      endProgress();
      allSolved = allSolved && r.solved;
      formats::writeFileAtomically(a->out + "/curve-" + p.control + ".csv", formats::curveCsv(r.curve));
      const std::vector<render::CurveSeries> series{{std::string(p.control) + ", seed " + std::to_string(a->seed), &r.curve,
                                                     r.solved ? r.epochs_to_solution : -1, r.solved ? r.solution_length : -1}};
      formats::writeFileAtomically(a->out + "/curve-" + p.control + ".svg",
                                   render::curveSvg(series, std::string("Door action, ") + p.control + " control"));
      nlohmann::ordered_json row;
      row["control"] = p.control;
      row["states"] = task.stateCount();
      row["actions_per_state"] = task.actionCount();
      row["epochs_to_solution"] = r.solved ? nlohmann::ordered_json(r.epochs_to_solution) : nlohmann::ordered_json(nullptr);
      row["solution_length"] = r.solved ? nlohmann::ordered_json(r.solution_length) : nlohmann::ordered_json(nullptr);
      row["wall_seconds"] = r.wall_seconds;
      row["solved"] = r.solved;
      row["paper"] = {{"states", p.states_value},
                      {"actions_per_state", p.actions_per_state},
                      {"epochs_to_solution", p.epochs_value},
                      {"solution_length", p.length_value > 0 ? nlohmann::ordered_json(p.length_value) : nlohmann::ordered_json(nullptr)},
                      {"wall_seconds", p.seconds}};
      rows.push_back(row);
      results.push_back(r);
    }
    if (a->json) {
      std::cout << nlohmann::ordered_json{{"rows", rows}}.dump(2) << "\n";
    } else {
      std::printf("Door action on the default Biped (1.75 m), seed %llu; the paper: Pentium 4 1.5 GHz inside 3ds Max.\n\n",
                  static_cast<unsigned long long>(a->seed));
      std::printf("%-8s %-6s %12s %14s %19s %16s %13s\n", "control", "source", "states", "actions/state", "epochs to solution",
                  "solution length", "wall seconds");
      for (std::size_t k = 0; k < results.size(); ++k) {
        const learn::TrainingResult& r = results[k];
        const PaperRow& p = kPaper[k];
        std::printf("%-8s %-6s %12s %14d %19s %16s %13.3f\n", p.control, "kine", thousands(rows[k]["states"].get<long>()).c_str(),
                    rows[k]["actions_per_state"].get<int>(), r.solved ? std::to_string(r.epochs_to_solution).c_str() : "unsolved",
                    r.solved ? std::to_string(r.solution_length).c_str() : "-", r.wall_seconds);
        std::printf("%-8s %-6s %12s %14d %19s %16s %13.0f\n", "", "paper", p.states, p.actions_per_state, p.epochs, p.length,
                    p.seconds);
      }
      std::printf("\nCurves: %s/curve-fk.svg, curve-ik.svg, curve-fk6.svg (and .csv)\n", a->out.c_str());
    }
    return allSolved ? kExitOk : kExitFailed;
  };
}

}  // namespace kine::cli
