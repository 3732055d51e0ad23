#include "tools/learn_run.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "formats/action_json.h"
#include "formats/atomic_file.h"
#include "formats/curve.h"
#include "render/curve_plot.h"
#include "formats/input_error.h"
#include "formats/interrupt_cleanup.h"
#include "learn/bake.h"
#include "learn/make_task.h"
#include "learn/recorded.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/progress_line.h"

namespace kine::cli {

namespace {
ProgressLine& learnProgress() {
  static ProgressLine line;
  return line;
}

std::string actionFileName(std::size_t variant) {
  return variant == 0 ? "action.json" : "action-" + std::to_string(variant + 1) + ".json";
}

std::string secondsText(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 0.1 ? "%.4f" : "%.2f", s);
  return buf;
}

std::string actionList(const learn::Task& task, const learn::Solution& sol) {
  std::string out;
  for (std::size_t k = 0; k < sol.actions.size(); ++k) {
    if (!out.empty()) out += ", ";
    out += task.action(sol.actions[k]).name;
    out += task.stepNote(task.eventStage(sol.states[k], sol.event[k] != 0), task.eventStage(sol.states[k + 1], sol.event[k + 1] != 0));
  }
  return out;
}

std::string taskTitle(const learn::Task& task) {
  if (task.kind() == learn::TaskKind::kDoor) return "Learning to open the door and walk through it";
  char lift[32];
  std::snprintf(lift, sizeof lift, "%.0f cm", task.options().lift_m * 100.0);
  return "Learning to grab the " + task.options().object + " and lift it " + lift;
}
// The job's task; a scene the character cannot start in (or without the object to grab) is
// the scene file's mistake: said with the file.
std::unique_ptr<learn::Task> makeJobTask(const LearnJob& job, const Skeleton& skeleton, const learn::TaskOptions& taskOptions,
                                         const learn::DoorSceneOptions& scene) {
  try {
    return learn::makeTask(taskOptions.kind, skeleton, taskOptions, scene);
  } catch (const std::invalid_argument& e) {
    // A scene the character cannot start in (or without the object to grab) is the scene
    // file's mistake: say which file.
    const std::string what = e.what();
    const bool sceneMistake = what.rfind("door scene", 0) == 0 || what.rfind("scene", 0) == 0 || what.rfind("grab task: expected an obstacle", 0) == 0 ||
                              what.rfind("grab task: '", 0) == 0;
    if (sceneMistake) throw formats::InputError((job.scene_file.empty() ? std::string("the default scene (scenes/door.json)") : job.scene_file) + ": " + what);
    throw;
  }
}

// --json: the summary object.
void printJsonSummary(const learn::Task& task, const learn::TaskOptions& taskOptions, const learn::DoorSceneOptions& scene,
                      const learn::BodyGrid& grid, const std::vector<learn::TrainingResult>& results, const std::vector<std::string>& files,
                      int shortestLength) {
  const learn::TrainingResult& main = results.front();
  nlohmann::ordered_json s;
  s["task"] = learn::taskKindName(task.kind());
  s["control"] = learn::controlName(taskOptions.control);
  s["seed"] = main.seed;
  s["solved"] = main.solved;
  s["states"] = task.stateCount();
  if (task.kind() == learn::TaskKind::kDoor) {
    s["grid"] = {{"step_degrees", taskOptions.step_degrees},
                 {"walk_step_cm", taskOptions.walk_step_m * 100.0f},
                 {"palm_step_cm", taskOptions.palm_step_m * 100.0f},
                 {"wall_distance", scene.wall_distance},
                 {"scaled", grid.scaled}};
  }
  s["actions_per_state"] = task.actionCount();
  s["epochs_to_solution"] = main.solved ? nlohmann::ordered_json(main.epochs_to_solution) : nlohmann::ordered_json(nullptr);
  s["epochs_run"] = main.epochs_run;
  s["solution_length"] = main.solved ? nlohmann::ordered_json(main.solution_length) : nlohmann::ordered_json(nullptr);
  s["shortest_possible"] = shortestLength > 0 ? nlohmann::ordered_json(shortestLength) : nlohmann::ordered_json(nullptr);
  s["wall_seconds"] = main.wall_seconds;
  s["states_visited"] = main.states_visited;
  s["q_table"] = {{"kind", main.q_sparse ? "sparse" : "dense"}, {"rows", main.q_rows}, {"bytes", main.q_bytes}};
  s["memo"] = {{"kind", main.memo_sparse ? "sparse" : "dense"}, {"bytes", main.memo_bytes}};
  nlohmann::ordered_json variants = nlohmann::ordered_json::array();
  for (std::size_t v = 0; v < results.size(); ++v) {
    variants.push_back({{"file", files[v]},
                        {"seed", results[v].seed},
                        {"solved", results[v].solved},
                        {"solution_length", results[v].solution_length},
                        {"epochs_to_solution", results[v].epochs_to_solution},
                        {"edit_distance_to_first", learn::editDistance(results[v].solution.actions, main.solution.actions)}});
  }
  s["variants"] = variants;
  s["files"] = files;
  std::cout << s.dump(2) << "\n";
}

// The summary lines on stdout.
void printSummary(const LearnJob& job, const learn::Task& task, const learn::TaskOptions& taskOptions, const learn::BodyGrid& grid,
                  const learn::ShortestSearch& search, const std::vector<learn::TrainingResult>& results, const std::vector<std::string>& files,
                  int shortestLength) {
  const learn::TrainingResult& main = results.front();
  std::ostringstream out;
  out << job.label << ": " << (task.kind() == learn::TaskKind::kGrab ? "grab task, " : "") << learn::controlName(taskOptions.control)
      << " control, seed " << main.seed << ": ";
  if (main.solved) {
    out << "solved in " << main.epochs_to_solution << " epochs (" << secondsText(main.wall_seconds) << " s), "
        << main.solution_length << " actions";
    if (shortestLength > 0) out << " (shortest possible " << shortestLength << ")";
    if (search.result == learn::SearchResult::kUnknown) out << " (shortest possible unknown)";
  } else {
    out << "not solved in " << main.epochs_run << " epochs (" << secondsText(main.wall_seconds) << " s)";
  }
  out << "\n";
  for (const std::string& line : grid.scaled) out << "  grid for this body: " << line << "\n";
  out << "  states " << task.stateCount() << ", actions per state " << task.actionCount() << ", states visited "
      << main.states_visited << "\n";
  out << "  " << (main.solved ? "actions: " : "best attempt: ") << actionList(task, main.solution) << "\n";
  for (std::size_t v = 1; v < results.size(); ++v) {
    out << "  variant " << v + 1 << " (seed " << results[v].seed << "): " << results[v].solution_length
        << " actions, edit distance " << learn::editDistance(results[v].solution.actions, main.solution.actions)
        << " from the first: " << actionList(task, results[v].solution) << "\n";
  }
  if (static_cast<int>(results.size()) < job.variants) {
    out << "  found " << results.size() << " distinct solutions of the " << job.variants << " asked for\n";
  }
  out << "  wrote";
  for (std::size_t k = 0; k < files.size(); ++k) out << (k ? ", " : " ") << files[k];
  out << "\n";
  std::cout << out.str();
}
}  // namespace

std::vector<std::string> learnOutputFiles(const LearnJob& job) {
  std::vector<std::string> files;
  for (int v = 0; v < job.variants; ++v) files.push_back(job.out + "/" + actionFileName(static_cast<std::size_t>(v)));
  files.push_back(job.out + "/curve.csv");
  files.push_back(job.out + "/curve.svg");
  return files;
}

std::vector<std::string> prepareOutputFolder(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> made;  // the missing folders, innermost first while looking
  for (std::filesystem::path p = std::filesystem::path(dir).lexically_normal(); !p.empty() && !std::filesystem::exists(p, ec);
       p = p.parent_path()) {
    made.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  std::reverse(made.begin(), made.end());
  // Listed before they exist, so that a Ctrl-C from here on takes them back; they stay listed
  // for the caller's OutputsMade (or, in reproduce, until the process ends).
  for (const std::string& f : made) formats::removeOnInterrupt(f, true);
  OutputsMade undo;  // a folder made here that cannot be written to goes again
  undo.folders(made);
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot write to " + dir + ": " + ec.message());
  const std::string probe = dir + "/.kine-write-test";
  formats::removeOnInterrupt(probe);
  try {
    formats::writeFileAtomically(probe, "");
  } catch (const std::runtime_error& e) {
    formats::keepOnInterrupt(probe);
    throw OutputError(e.what());
  }
  std::filesystem::remove(probe, ec);
  formats::keepOnInterrupt(probe);
  undo.handOver();
  return made;
}

void OutputsMade::folders(std::vector<std::string> made) { folders_ = std::move(made); }

void OutputsMade::keep() {
  keep_ = true;
  unlist();
}

void OutputsMade::unlist() {
  for (const std::string& f : files_) formats::keepOnInterrupt(f);
  for (const std::string& f : folders_) formats::keepOnInterrupt(f);
}

OutputsMade::~OutputsMade() {
  if (keep_) return;
  unlist();
  std::error_code ec;
  for (const std::string& f : files_) std::filesystem::remove(f, ec);
  for (auto it = folders_.rbegin(); it != folders_.rend(); ++it) {
    if (std::filesystem::is_empty(*it, ec) && !ec) std::filesystem::remove(*it, ec);
  }
}

void OutputsMade::file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(path, ec))) return;
  files_.push_back(path);
  formats::removeOnInterrupt(path);
}

learn::TrainingOptions withProgress(learn::TrainingOptions options, const std::string& label) {
  if (!learnProgress().enabled()) return options;
  const int limit = options.max_epochs;
  options.progress = [label, limit](const learn::TrainingProgress& p) {
    ProgressState s;
    s.label = label;
    s.unit = "epoch";
    s.unit_first = true;
    s.done = p.epoch;
    s.total = limit;
    s.elapsed_seconds = p.elapsed_seconds;
    s.details = "states visited " + groupedNumber(static_cast<long long>(p.states_visited)) + ", best " +
                (p.best_length > 0 ? std::to_string(p.best_length) : std::string("none"));
    s.may_end_early = true;  // solved stops it
    learnProgress().show(s);
  };
  return options;
}

void endProgress() { learnProgress().clear(); }

int runLearnJob(const LearnJob& job) {
  learn::validate(job.training);
  if (job.variants < 1 || job.variants > learn::kMaxVariants) {
    throw std::invalid_argument("--variants: expected an integer from 1 to " + std::to_string(learn::kMaxVariants) + ", got " +
                                std::to_string(job.variants));
  }
  checkOutputsAreNotInputs("--out", learnOutputFiles(job), job.inputs);

  const Skeleton skeleton = makeBiped(job.character);
  learn::TaskOptions taskOptions = job.task;
  taskOptions.root_name = job.character.root_name;
  if (taskOptions.kind == learn::TaskKind::kDoor) {
    taskOptions.arm = job.scene.hinge_on_left ? Side::kRight : Side::kLeft;  // the hand on the knob's side
  }
  // The door task's grid follows the body: steps from its leg and arm, the start from its reach.
  learn::BodyGrid grid;
  try {
    grid = learn::followBody(skeleton, taskOptions, job.scene, job.grid_given);
  } catch (const std::invalid_argument&) {
    grid.task = taskOptions;  // options out of range: the task's constructor below says which
    grid.scene = job.scene;
  }
  taskOptions = grid.task;
  const learn::DoorSceneOptions& scene = grid.scene;
  const std::unique_ptr<learn::Task> built = makeJobTask(job, skeleton, taskOptions, scene);
  const learn::Task& task = *built;
  // The breadth-first search over every state first: a goal no sequence of actions reaches is
  // said at once, not after every epoch has run. A space too large for it (two arms) gives up
  // after learn::kShortestNodeBudget (state, event) pairs: the shortest is then unknown, and
  // learning goes on.
  const learn::ShortestSearch search = learn::searchShortest(task);
  const learn::Solution& shortest = search.solution;
  const int shortestLength = shortest.reaches_goal ? static_cast<int>(shortest.actions.size()) : -1;
  if (search.result == learn::SearchResult::kUnknown && !job.quiet) {
    std::cerr << job.label << ": the shortest solution is unknown (the breadth-first search stopped after " << search.nodes
              << " of the " << 2 * task.stateCount() << " (state, door) pairs without reaching the goal); learning anyway\n";
  }
  if (search.result == learn::SearchResult::kNone) {
    if (job.quiet) return 1;
    for (const std::string& line : grid.scaled) std::cerr << job.label << ": grid for this body: " << line << "\n";
    std::cerr << job.label << ": unsolvable: no sequence of at most 64 of these actions reaches the goal for this body in this scene "
              << "(breadth-first search over its " << task.stateCount() << " states); nothing learned or written. " << task.unsolvableHint()
              << "\n";
    if (const std::string why = task.reachReason(scene); !why.empty()) std::cerr << job.label << ": " << why << "\n";
    return 1;
  }
  OutputsMade made;
  made.folders(prepareOutputFolder(job.out));
  const learn::TrainingOptions training =
      job.quiet ? job.training : withProgress(job.training, job.label + " " + learn::controlName(taskOptions.control));
  std::vector<learn::TrainingResult> results = learn::learnVariants(task, training, job.variants);
  if (!job.quiet) endProgress();
  // Solved means a clean motion: each solution baked as `kine export` bakes it, every frame
  // checked. The learner checks every frame the bake plays, so this holds by construction; a
  // collision here is a defect, said, and never counted as solved.
  std::vector<std::string> unclean;
  const bool mainFound = !results.empty() && results.front().solved;
  for (learn::TrainingResult& r : results) {
    if (!r.solved) continue;
    learn::BakeReport report;
    learn::bakeSolution(task, r.solution, {}, &report);
    if (report.first_collision_frame < 0) continue;
    r.solved = false;
    unclean.push_back("seed " + std::to_string(r.seed) + ": the baked motion collides at frame " + std::to_string(report.first_collision_frame) +
                      " (" + report.first_collision + ")");
  }

  std::vector<std::string> files;
  const learn::TrainingResult& main = results.front();
  for (std::size_t v = 0; v < results.size(); ++v) {
    learn::TrainingOptions seeded = job.training;
    seeded.seed = results[v].seed;
    const formats::ActionFile file = formats::actionFileOf(task, job.character, scene, seeded, results[v], static_cast<int>(v) + 1, shortestLength);
    const std::string name = actionFileName(v);
    made.file(job.out + "/" + name);
    formats::writeFileAtomically(job.out + "/" + name, formats::actionToJson(file).dump(2) + "\n");
    files.push_back(job.out + "/" + name);
  }
  made.file(job.out + "/curve.csv");
  made.file(job.out + "/curve.svg");
  formats::writeFileAtomically(job.out + "/curve.csv", formats::curveCsv(main.curve));
  files.push_back(job.out + "/curve.csv");
  std::vector<render::CurveSeries> series{{std::string(learn::controlName(taskOptions.control)) + ", seed " + std::to_string(main.seed),
                                           &main.curve, main.solved ? main.epochs_to_solution : -1,
                                           main.solved ? main.solution_length : -1}};
  formats::writeFileAtomically(job.out + "/curve.svg",
                               render::curveSvg(series, taskTitle(task) + " (" + std::string(learn::controlName(taskOptions.control)) + " control)"));
  files.push_back(job.out + "/curve.svg");
  made.keep();  // every file complete: from here on the outputs stay

  for (const std::string& u : unclean) std::cerr << job.label << ": not counted as solved: " << u << "\n";
  if (job.quiet) {
    return main.solved ? 0 : 1;
  } else if (job.json) {
    printJsonSummary(task, taskOptions, scene, grid, results, files, shortestLength);
  } else {
    printSummary(job, task, taskOptions, grid, search, results, files, shortestLength);
  }
  if (!main.solved && mainFound) {
    std::cerr << job.label << ": the solution found bakes with a collision (said above), so it is not counted; wrote it, marked unsolved, to "
              << files.front() << " (the learner checks every frame the bake plays, so this is a defect of kine's: try another --seed)\n";
    return 1;
  }
  if (!main.solved) {
    std::cerr << job.label << ": not solved within " << job.training.max_epochs << " epochs; wrote the best attempt, marked unsolved, to "
              << files.front()
              << (shortestLength > 0 ? " (a solution of " + std::to_string(shortestLength) + " actions exists: try more --epochs)\n"
                                     : std::string(" (try more --epochs)\n"));
    return 1;
  }
  return 0;
}

}  // namespace kine::cli
