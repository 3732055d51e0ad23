#include "tools/batch_run.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <sched.h>
#include <unistd.h>

#include "formats/atomic_file.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "formats/json_input.h"
#include "formats/scene_json.h"
#include "learn/door_scene.h"
#include "tools/batch_hash.h"
#include "tools/batch_lock.h"
#include "tools/batch_memory.h"
#include "tools/commands.h"
#include "tools/learn_run.h"
#include "tools/progress_line.h"

namespace kine::cli {

namespace {

constexpr const char* kMarkerName = "done.json";
constexpr int kMarkerVersion = 2;  // 2: "outputs" (each file's size and SHA-256); 1 had none
const std::vector<std::string> kOutputNames = {"action.json", "curve.csv", "curve.svg"};

// Hashes of input files, each file read once per command.
class InputHasher {
 public:
  std::string file(const std::string& path) {
    auto it = files_.find(path);
    if (it == files_.end()) it = files_.emplace(path, sha256Hex(formats::readText(path))).first;
    return it->second;
  }
  // A scene file and the mesh files it names (relative to its folder).
  std::string scene(const std::string& path) {
    auto it = scenes_.find(path);
    if (it != scenes_.end()) return it->second;
    std::string text = "scene " + file(path);
    const formats::SceneFile read = formats::readSceneFile(path);
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    for (const formats::SceneMeshReport& m : read.meshes) {
      const std::string mesh = !m.file.empty() && m.file[0] == '/' ? m.file : (folder / m.file).string();
      text += "\nmesh " + m.file + " " + file(mesh);
    }
    return scenes_.emplace(path, text).first->second;
  }
  // What decides a job's outputs: its entry, the kine that runs it and the bytes of its files.
  std::string job(const BatchPlan& plan, const BatchJob& job) {
    const BatchCharacter& c = plan.characters[job.character];
    const BatchAction& a = plan.actions[job.action];
    Sha256 h;
    h.add("kine batch job inputs 1\n").add(canonicalEntry(plan, job)).add("\nkine ").add(KINE_VERSION);
    h.add("\ncharacter ").add(c.file.empty() ? "-" : file(c.file));
    h.add("\n").add(a.scene.empty() ? "scene -" : scene(a.scene));
    return h.hex();
  }

 private:
  std::map<std::string, std::string> files_, scenes_;
};

// One file a job wrote, as its marker records it.
struct OutputRecord {
  std::string file;  // in the job's folder
  std::uint64_t bytes = 0;
  std::string sha256;
};

struct Marker {
  std::string hash, result;
  nlohmann::json solution_length;  // a number, or null when not solved
  std::optional<std::vector<OutputRecord>> outputs;  // none in a marker of an older kine
};

// A marker that cannot be read is no marker: its job runs again.
std::optional<Marker> readMarker(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  try {
    const nlohmann::json j = formats::parseJson(formats::readText(path), path);
    if (j.value("format", "") != "kine-batch-done") return std::nullopt;
    Marker m{j.at("inputs_hash").get<std::string>(), j.at("result").get<std::string>(), j.value("solution_length", nlohmann::json()), std::nullopt};
    if (j.contains("outputs")) {
      std::vector<OutputRecord> outputs;
      for (const nlohmann::json& o : j.at("outputs")) {
        OutputRecord r{o.at("file").get<std::string>(), o.at("bytes").get<std::uint64_t>(), o.at("sha256").get<std::string>()};
        // A name in the job's folder, nothing else: the marker is a file a user can edit.
        if (r.file.empty() || r.file.find('/') != std::string::npos || r.file[0] == '.') return std::nullopt;
        outputs.push_back(std::move(r));
      }
      m.outputs = std::move(outputs);
    }
    return m;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

OutputRecord recordOutput(const std::string& folder, const std::string& name) {
  const std::string bytes = formats::readText(folder + "/" + name);
  return OutputRecord{name, bytes.size(), sha256Hex(bytes)};
}

// Empty when every output the marker records is in the folder with its size and hash; else
// which file and why ("jobs/a/door-fk/v1/action.json is 812 bytes, its marker says 4521").
std::string outputsProblem(const std::string& dir, const std::string& out, const Marker& marker) {
  const std::string shown = out + "/";
  if (!marker.outputs) return "its marker " + shown + kMarkerName + " records no output sizes and hashes (an older kine wrote it)";
  if (marker.result != "unsolvable") {  // a job that learned wrote all three
    for (const std::string& name : kOutputNames) {
      const bool recorded = std::any_of(marker.outputs->begin(), marker.outputs->end(), [&](const OutputRecord& r) { return r.file == name; });
      if (!recorded) return "its marker " + shown + kMarkerName + " records no size and hash for " + name;
    }
  }
  for (const OutputRecord& r : *marker.outputs) {
    const std::string path = dir + "/" + out + "/" + r.file;
    std::error_code ec;
    const auto status = std::filesystem::symlink_status(path, ec);
    if (ec || !std::filesystem::exists(status)) return shown + r.file + " is missing";
    if (!std::filesystem::is_regular_file(status)) return shown + r.file + " is not a regular file";
    std::string bytes;
    try {
      bytes = formats::readText(path);
    } catch (const std::exception&) {
      return shown + r.file + " cannot be read";
    }
    if (bytes.size() != r.bytes) {
      return shown + r.file + " is " + std::to_string(bytes.size()) + " bytes, its marker says " + std::to_string(r.bytes);
    }
    if (sha256Hex(bytes) != r.sha256) return shown + r.file + " has changed since the job ran (its SHA-256 is not the one its marker records)";
  }
  return "";
}

std::string jobFolder(const std::string& dir, const BatchJob& job) { return dir + "/" + job.out; }

// A job about to run owns its folder: outputs and marker of an earlier run go first, with the
// hidden temporaries of a run that was killed while writing, so that whatever is there after
// a crash is this run's, complete files only, and never marked done.
void clearJobFolder(const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw OutputError("cannot write to " + folder + ": " + ec.message());
  std::filesystem::remove(folder + "/" + kMarkerName, ec);
  for (const std::string& name : kOutputNames) std::filesystem::remove(folder + "/" + name, ec);
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".kine-tmp-") != std::string::npos) std::filesystem::remove(entry.path(), ec);
  }
}

struct Outcome {
  std::size_t job = 0;
  std::string result;   // solved, not solved, unsolvable, error
  std::string message;  // for an error
  nlohmann::json solution_length;
  bool skipped = false;  // done before, inputs unchanged
  double wall_seconds = 0.0;
  std::int64_t heap_bytes = 0;
};

struct JobInputs {
  BipedOptions character;
  learn::DoorSceneOptions scene;
  bool wall_distance_given = false;  // the scene file gives it; otherwise it follows the body
};

// A job's marker that makes it finished as things are now (done or failed): its inputs' hash
// current, and every output it records there with its size and hash.
std::optional<Marker> finishedMarker(const std::string& dir, const BatchJob& job, const std::string& hash, std::string* problem) {
  std::optional<Marker> marker = readMarker(jobFolder(dir, job) + "/" + kMarkerName);
  if (!marker || marker->hash != hash) return std::nullopt;
  std::string why = outputsProblem(dir, job.out, *marker);
  if (why.empty()) return marker;
  if (problem) *problem = std::move(why);
  return std::nullopt;
}

void note(const std::string& line) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  std::cerr << line << "\n" << std::flush;
}

Outcome runJob(const std::string& dir, const BatchPlan& plan, const BatchJob& job, const std::string& hash, const JobInputs& inputs) {
  Outcome o;
  o.job = job.index;
  const BatchCharacter& c = plan.characters[job.character];
  const BatchAction& a = plan.actions[job.action];
  const std::string folder = jobFolder(dir, job);
  const auto start = std::chrono::steady_clock::now();
  startHeapPeak();
  BatchLock jobLock;
  try {
    // Runs that share the folder (shards, array tasks) may still both select one job: the
    // second waits for the first and takes its result.
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw OutputError("cannot write to " + folder + ": " + ec.message());
    jobLock = BatchLock::wait(jobLockPath(folder), BatchLock::Mode::kExclusive, [&](const std::string& holder) {
      note("kine batch run: job " + std::to_string(job.index) + " " + jobName(plan, job) + " is being run by " + holder + " (" +
           jobLockPath(folder) + "); waiting for it");
    });
    if (const std::optional<Marker> marker = finishedMarker(dir, job, hash, nullptr)) {
      o.result = marker->result;
      o.solution_length = marker->solution_length;
      o.skipped = true;
      return o;
    }
    clearJobFolder(folder);
    LearnJob learn;
    learn.character = inputs.character;
    learn.scene = inputs.scene;
    learn.grid_given.wall_distance = inputs.wall_distance_given;
    learn.scene_file = a.scene;
    learn.task.kind = a.task == BatchTask::kGrab ? learn::TaskKind::kGrab : learn::TaskKind::kDoor;
    learn.task.control = a.control;
    learn.task.door = a.door;
    learn.task.both_arms = a.both_arms;
    learn.training.seed = job.seed;
    learn.training.max_epochs = a.epochs;
    learn.variants = 1;
    learn.out = folder;
    learn.inputs = {c.file, a.scene};
    learn.label = "kine batch";
    learn.quiet = true;
    const int status = runLearnJob(learn);
    const std::string action = folder + "/action.json";
    o.result = status == 0 ? "solved" : std::filesystem::exists(action, ec) ? "not solved" : "unsolvable";
    if (status == 0) {
      o.solution_length = formats::parseJson(formats::readText(action), action).at("stats").at("solution_length");
    }
    nlohmann::ordered_json marker;
    marker["format"] = "kine-batch-done";
    marker["version"] = kMarkerVersion;
    marker["job"] = job.index;
    marker["name"] = jobName(plan, job);
    marker["seed"] = job.seed;
    marker["inputs_hash"] = hash;
    marker["result"] = o.result;
    marker["solution_length"] = o.solution_length;
    // What is on disk now, read back: status and merge take the job as done only while every
    // one of these files is there with this size and hash.
    marker["outputs"] = nlohmann::ordered_json::array();
    if (o.result != "unsolvable") {
      for (const std::string& name : kOutputNames) {
        const OutputRecord r = recordOutput(folder, name);
        marker["outputs"].push_back({{"file", r.file}, {"bytes", r.bytes}, {"sha256", r.sha256}});
      }
    }
    formats::writeFileAtomically(folder + "/" + kMarkerName, marker.dump(2) + "\n");
  } catch (const std::exception& e) {
    o.result = "error";
    o.message = e.what();
  }
  o.heap_bytes = heapPeakBytes();
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

std::string megabytes(std::int64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 10 ? "%.2f s" : "%.1f s", s);
  return buf;
}

std::string describe(const BatchPlan& plan, const Outcome& o) {
  const BatchJob& job = plan.jobs[o.job];
  std::string s = "job " + std::to_string(job.index) + " " + jobName(plan, job) + ": " + o.result;
  if (o.result == "solved" && o.solution_length.is_number()) s += ", " + std::to_string(o.solution_length.get<int>()) + " actions";
  if (o.result == "not solved") {
    const int epochs = plan.actions[job.action].epochs;
    s += " within " + std::to_string(epochs) + (epochs == 1 ? " epoch" : " epochs") + " (best attempt in " + job.out + "/action.json)";
  }
  if (o.result == "unsolvable") s += " (no sequence of actions reaches the goal for this body in this scene; nothing written)";
  if (!o.message.empty()) s += ": " + o.message;
  if (o.skipped) s += " (run meanwhile by another kine batch run)";
  return s;
}

std::vector<std::size_t> selectJobs(const BatchPlan& plan, const BatchRunOptions& options) {
  std::vector<std::size_t> selected;
  if (options.index) {
    if (*options.index >= plan.jobs.size()) {
      throw std::invalid_argument("--index: expected a job from 0 to " + std::to_string(plan.jobs.size() - 1) + ", got " +
                                  std::to_string(*options.index));
    }
    return {*options.index};
  }
  for (const BatchJob& job : plan.jobs) {
    if (static_cast<int>(job.index % static_cast<std::size_t>(options.shards)) == options.shard) selected.push_back(job.index);
  }
  return selected;
}

// The progress line: jobs finished of those to run, failed and running.
void showProgress(ProgressLine& progress, std::size_t reported, std::size_t total, std::chrono::steady_clock::time_point start, std::size_t failed,
                  int running) {
  ProgressState s;
  s.label = "kine batch run";
  s.unit = "jobs finished";
  s.done = static_cast<long long>(reported);
  s.total = static_cast<long long>(total);
  s.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.details = std::to_string(failed) + " failed, " + std::to_string(running) + " running";
  progress.show(s);
}

// A run's figures: what was solved and skipped, the heap peaks of the jobs run, the process's
// peak, the rate.
struct RunSummary {
  std::size_t solved = 0, skipped = 0;
  std::vector<std::int64_t> heaps;  // sorted
  std::int64_t rss = 0;
  double wall = 0.0, perMinute = 0.0;
};

RunSummary summarise(const std::vector<Outcome>& outcomes, std::size_t ran, double wall) {
  RunSummary r;
  r.wall = wall;
  for (const Outcome& o : outcomes) {
    r.solved += o.result == "solved";
    r.skipped += o.skipped;
    if (!o.skipped) r.heaps.push_back(o.heap_bytes);
  }
  std::sort(r.heaps.begin(), r.heaps.end());
  r.rss = processPeakRssBytes();
  r.perMinute = ran == 0 || wall <= 0 ? 0.0 : static_cast<double>(ran) / wall * 60.0;
  return r;
}

// --json: the run's summary object.
void printRunJson(const BatchPlan& plan, const std::vector<std::size_t>& selected, const std::vector<std::size_t>& todo,
                  const std::vector<Outcome>& outcomes, int workers, const RunSummary& summary) {
  const std::size_t solved = summary.solved, skipped = summary.skipped;
  const double wall = summary.wall, perMinute = summary.perMinute;
  const std::int64_t rss = summary.rss;
  nlohmann::ordered_json s;
  s["jobs"] = selected.size();
  s["ran"] = todo.size();
  s["skipped"] = skipped;
  s["solved"] = solved;
  s["failed"] = selected.size() - solved;
  s["workers"] = todo.empty() ? 0 : workers;
  s["wall_seconds"] = wall;
  s["jobs_per_minute"] = perMinute;
  s["process_peak_rss_bytes"] = rss;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Outcome& o : outcomes) {
    const BatchJob& job = plan.jobs[o.job];
    nlohmann::ordered_json j;
    j["index"] = job.index;
    j["name"] = jobName(plan, job);
    j["seed"] = job.seed;
    j["out"] = job.out;
    j["result"] = o.result;
    j["skipped"] = o.skipped;
    j["solution_length"] = o.solution_length;
    if (!o.skipped) {
      j["wall_seconds"] = o.wall_seconds;
      j["heap_peak_bytes"] = o.heap_bytes;
    }
    if (!o.message.empty()) j["message"] = o.message;
    list.push_back(j);
  }
  s["results"] = list;
  std::cout << s.dump(2) << "\n";
}

// The run's summary lines on stdout.
void printRun(const std::string& dir, const BatchPlan& plan, const std::vector<std::size_t>& selected, const std::vector<std::size_t>& todo,
              const std::vector<Outcome>& outcomes, int workers, const RunSummary& summary) {
  const std::size_t solved = summary.solved, skipped = summary.skipped;
  const double wall = summary.wall, perMinute = summary.perMinute;
  const std::int64_t rss = summary.rss;
  const std::vector<std::int64_t>& heaps = summary.heaps;
  std::ostringstream out;
  out << "kine batch run: " << selected.size() << " of " << plan.jobs.size() << " jobs in " << dir << ": " << solved << " solved, "
      << selected.size() - solved << " failed";
  if (skipped > 0) out << " (" << skipped << " done before with the same inputs, skipped)";
  out << "\n";
  if (!todo.empty()) {
    char rate[160];
    std::snprintf(rate, sizeof rate, "  ran %zu on %d worker%s in %s (%.0f jobs per minute)", todo.size(), workers, workers == 1 ? "" : "s",
                  seconds(wall).c_str(), perMinute);
    out << rate << "\n";
    if (!heaps.empty()) {
      out << "  memory: heap peak per job " << megabytes(heaps[heaps.size() / 2]) << " median, " << megabytes(heaps.back())
          << " max; process peak resident " << megabytes(rss) << "\n";
    }
  }
  for (const Outcome& o : outcomes) {
    if (o.result != "solved") out << "  failed: " << describe(plan, o) << "\n";
  }
  std::cout << out.str();
}

}  // namespace

int availableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return std::max(1u, std::thread::hardware_concurrency());
}

int runBatch(const std::string& dir, const BatchRunOptions& options) {
  // A run of every job has the folder to itself; shards and single jobs (which promise to be
  // apart, and are guarded job by job all the same) share it with one another. The lock comes
  // before jobs.json is read, so that no plan rewrites it under the run (a folder that is not
  // there has no lock to take: reading its jobs.json says so).
  const bool whole = !options.index && options.shards == 1;
  std::error_code ec;
  BatchLock folderLock;
  if (std::filesystem::is_directory(dir, ec)) {
    folderLock = BatchLock::take(batchLockPath(dir), whole ? BatchLock::Mode::kExclusive : BatchLock::Mode::kShared,
                                 "another kine batch command is using " + dir +
                                     "; nothing was run (wait for it to end; runs of one folder at once each take a --shard I/N" +
                                     std::string(whole ? ")" : " of one N, or an --index of their own)"));
  }
  const BatchPlan plan = readJobsFile(dir);
  const std::vector<std::size_t> selected = selectJobs(plan, options);
  const auto start = std::chrono::steady_clock::now();

  // Which jobs are done already, and the inputs of the others, read here on one thread: a file
  // that has gone bad since the plan is said before any job runs.
  InputHasher hasher;
  std::vector<std::string> hashes(plan.jobs.size());
  std::vector<Outcome> outcomes;
  std::vector<std::size_t> todo;
  std::map<std::size_t, BipedOptions> characters;
  std::map<std::size_t, formats::SceneFile> scenes;
  for (const std::size_t k : selected) {
    const BatchJob& job = plan.jobs[k];
    hashes[k] = hasher.job(plan, job);
    std::string problem;
    const std::optional<Marker> marker = finishedMarker(dir, job, hashes[k], &problem);
    if (!problem.empty()) note("kine batch run: job " + std::to_string(k) + " " + jobName(plan, job) + " runs again: " + problem);
    if (marker) {
      Outcome o;
      o.job = k;
      o.result = marker->result;
      o.solution_length = marker->solution_length;
      o.skipped = true;
      outcomes.push_back(o);
      continue;
    }
    todo.push_back(k);
    if (!characters.count(job.character)) {
      std::vector<std::string> notes;  // said once, at plan time
      characters.emplace(job.character, loadBatchCharacter(plan.characters[job.character], &notes));
    }
    const BatchAction& a = plan.actions[job.action];
    if (!scenes.count(job.action)) scenes.emplace(job.action, a.scene.empty() ? formats::SceneFile{} : formats::readSceneFile(a.scene));
  }

  const int cpus = options.workers > 0 ? options.workers : availableCpus();
  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(cpus), std::max<std::size_t>(todo.size(), 1)));

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Outcome> finished;
  std::atomic<std::size_t> next{0};
  int running = 0;
  std::vector<std::thread> pool;
  for (int w = 0; w < workers && !todo.empty(); ++w) {
    pool.emplace_back([&] {
      for (std::size_t t = next++; t < todo.size(); t = next++) {
        const BatchJob& job = plan.jobs[todo[t]];
        {
          std::lock_guard<std::mutex> lock(mutex);
          ++running;
        }
        Outcome o = runJob(dir, plan, job, hashes[job.index], JobInputs{characters.at(job.character), scenes.at(job.action).options, scenes.at(job.action).wall_distance_given});
        {
          std::lock_guard<std::mutex> lock(mutex);
          --running;
          finished.push_back(std::move(o));
        }
        changed.notify_one();
      }
    });
  }

  // The main thread reports: one line per finished job on stdout, a progress line on a terminal.
  std::size_t reported = 0, failed = 0;
  for (const Outcome& o : outcomes) failed += o.result != "solved";
  ProgressLine progress;
  while (reported < todo.size()) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait_for(lock, std::chrono::milliseconds(100), [&] { return !finished.empty(); });
    std::deque<Outcome> batch;
    batch.swap(finished);
    const int now = running;
    lock.unlock();
    for (Outcome& o : batch) {
      ++reported;
      failed += o.result != "solved";
      if (!options.json) {
        progress.clear();
        std::cout << "  " << describe(plan, o) << ", " << seconds(o.wall_seconds) << ", heap " << megabytes(o.heap_bytes) << "\n"
                  << std::flush;
      }
      outcomes.push_back(std::move(o));
    }
    if (progress.enabled()) showProgress(progress, reported, todo.size(), start, failed, now);
  }
  for (std::thread& t : pool) t.join();
  progress.clear();

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::sort(outcomes.begin(), outcomes.end(), [](const Outcome& a, const Outcome& b) { return a.job < b.job; });
  const RunSummary summary = summarise(outcomes, todo.size(), wall);
  if (options.json) {
    printRunJson(plan, selected, todo, outcomes, workers, summary);
  } else {
    printRun(dir, plan, selected, todo, outcomes, workers, summary);
  }
  return summary.solved == selected.size() ? 0 : 1;
}

std::vector<BatchJobState> batchJobStates(const std::string& dir, const BatchPlan& plan) {
  InputHasher hasher;
  std::vector<BatchJobState> states;
  for (const BatchJob& job : plan.jobs) {
    BatchJobState st;
    st.inputs_hash = hasher.job(plan, job);
    const std::optional<Marker> marker = readMarker(jobFolder(dir, job) + "/" + kMarkerName);
    const bool current = marker && marker->hash == st.inputs_hash;
    if (current) st.outputs_problem = outputsProblem(dir, job.out, *marker);
    const bool finished = current && st.outputs_problem.empty();
    if (marker) st.result = marker->result;
    if (marker && marker->solution_length.is_number_integer()) st.solution_length = marker->solution_length.get<int>();
    if (finished) {
      for (const OutputRecord& r : *marker->outputs) {
        if (r.file == "action.json") st.action_sha256 = r.sha256;
      }
    }
    st.kind = finished && marker->result == "solved" ? BatchJobState::kDone : finished ? BatchJobState::kFailed : BatchJobState::kPending;
    st.inputs_changed = marker.has_value() && !current;
    states.push_back(st);
  }
  return states;
}

const char* batchMarkerName() { return kMarkerName; }

std::string pendingReason(const BatchJobState& state) {
  if (!state.outputs_problem.empty()) return " (" + state.outputs_problem + ")";
  return state.inputs_changed ? " (inputs changed since it ran)" : "";
}

int printBatchStatus(const std::string& dir, bool json) {
  const BatchPlan plan = readJobsFile(dir);
  const std::vector<BatchJobState> states = batchJobStates(dir, plan);
  std::vector<std::string> done, failed, pending;
  std::size_t stale = 0, damaged = 0;
  nlohmann::ordered_json failedList = nlohmann::ordered_json::array(), pendingList = nlohmann::ordered_json::array();
  for (const BatchJob& job : plan.jobs) {
    const BatchJobState& st = states[job.index];
    const std::string name = "job " + std::to_string(job.index) + " " + jobName(plan, job);
    if (st.kind == BatchJobState::kDone) {
      done.push_back(name);
    } else if (st.kind == BatchJobState::kFailed) {
      failed.push_back(name + ": " + st.result);
      failedList.push_back({{"index", job.index}, {"name", jobName(plan, job)}, {"result", st.result}});
    } else {
      stale += st.inputs_changed;
      damaged += !st.outputs_problem.empty();
      pending.push_back(name + pendingReason(st));
      nlohmann::ordered_json p = {{"index", job.index}, {"name", jobName(plan, job)}, {"inputs_changed", st.inputs_changed},
                                  {"outputs_changed", !st.outputs_problem.empty()}};
      if (!st.outputs_problem.empty()) p["outputs_problem"] = st.outputs_problem;
      pendingList.push_back(p);
    }
  }
  if (json) {
    nlohmann::ordered_json s;
    s["jobs"] = plan.jobs.size();
    s["done"] = done.size();
    s["failed"] = failed.size();
    s["pending"] = pending.size();
    s["failed_jobs"] = failedList;
    s["pending_jobs"] = pendingList;
    std::cout << s.dump(2) << "\n";
  } else {
    std::cout << dir << ": " << plan.jobs.size() << " jobs: " << done.size() << " done, " << failed.size() << " failed, " << pending.size()
              << " pending";
    if (stale > 0 || damaged > 0) {
      std::cout << " (";
      if (stale > 0) std::cout << stale << " of them with inputs changed since they ran" << (damaged > 0 ? ", " : "");
      if (damaged > 0) std::cout << damaged << (stale > 0 ? "" : " of them") << " with outputs that are not what their job wrote";
      std::cout << ")";
    }
    std::cout << "\n";
    for (const std::string& f : failed) std::cout << "  failed: " << f << "\n";
    const std::size_t shown = std::min<std::size_t>(pending.size(), 10);
    for (std::size_t k = 0; k < shown; ++k) std::cout << "  pending: " << pending[k] << "\n";
    if (pending.size() > shown) std::cout << "  ... and " << pending.size() - shown << " more pending\n";
  }
  return 0;
}

std::string writeSlurmScript(const std::string& dir, const SlurmScriptOptions& options) {
  const BatchPlan plan = readJobsFile(dir);
  const std::string absDir = std::filesystem::absolute(dir).lexically_normal().string();
  std::error_code ec;
  const std::string kine = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec || kine.empty()) throw std::runtime_error("cannot find the path of this kine binary: " + ec.message());
  for (const std::string& part : {absDir, kine, options.partition}) {
    if (part.find_first_of("\n\r'\"$`\\") != std::string::npos) {
      throw std::invalid_argument("expected a path or partition without quotes, '$', '`', '\\' or line breaks, got '" + part + "'");
    }
  }
  // One array task per job, or per shard when the jobs are more than an array may have.
  const std::size_t tasks = std::min(plan.jobs.size(), kMaxSlurmArrayTasks);
  const bool perJob = tasks == plan.jobs.size();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by kine batch slurm: " << plan.jobs.size() << " kine batch jobs as a Slurm job array"
    << (perJob ? ", one job per array task" : ", one shard of the jobs per array task") << ".\n"
    << "# Submit with: sbatch " << absDir << "/batch.sbatch\n"
    << "#SBATCH --job-name=kine-batch\n"
    << "#SBATCH --array=0-" << tasks - 1;
  if (options.array_max > 0) s << "%" << options.array_max;
  s << "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << absDir << "/slurm/%A_%a.out\n";
  if (!options.partition.empty()) s << "#SBATCH --partition=" << options.partition << "\n";
  s << "set -eu\n";
  if (perJob) {
    s << "exec '" << kine << "' batch run '" << absDir << "' --index \"$SLURM_ARRAY_TASK_ID\" -j 1\n";
  } else {
    s << "exec '" << kine << "' batch run '" << absDir << "' --shard \"$SLURM_ARRAY_TASK_ID/" << tasks << "\" -j 1\n";
  }
  std::filesystem::create_directories(absDir + "/slurm", ec);
  if (ec) throw OutputError("cannot write to " + absDir + "/slurm: " + ec.message());
  const std::string path = dir + "/batch.sbatch";
  formats::writeFileAtomically(path, s.str());
  std::filesystem::permissions(path, std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec, std::filesystem::perm_options::add, ec);
  return path;
}

}  // namespace kine::cli
