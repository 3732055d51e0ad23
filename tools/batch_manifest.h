// kine batch's manifest (docs/batch.md): characters x actions x variants, expanded into numbered
// jobs with their inputs, seeds and output folders. `kine batch plan` writes the expansion to
// DIR/jobs.json, which holds the manifest's entries as written; `run`, `slurm` and `status`
// read that file alone, through the same readers, so a job means the same thing everywhere.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kine/biped.h"
#include "learn/door_task.h"
#include "tools/rig_file.h"

namespace kine::cli {

inline constexpr int kBatchFormatVersion = 1;
inline constexpr std::size_t kMaxBatchJobs = 100000;  // characters x actions x variants

// The tasks a manifest's action may name; the one place a new task is added.
enum class BatchTask { kDoor, kGrab };
// Throws std::invalid_argument("expected one of door, found 'x'") for another name.
BatchTask taskKindFromName(const std::string& name);
const char* taskName(BatchTask task);

struct BatchCharacter {
  std::string name;
  nlohmann::json entry;                // the manifest's object, as written
  std::optional<BipedOptions> biped;   // an inline "biped" object, read
  std::string file;                    // else the character file, its path resolved
  std::string file_where;              // "manifest:line:column" of "file", for messages
  RigOptions rig;                      // "units", "skin"
  float height = 1.75f;                // "height": what a rig of no human height is scaled to
};

struct BatchAction {
  std::string name;
  nlohmann::json entry;  // as written
  BatchTask task = BatchTask::kDoor;
  learn::Control control = learn::Control::kFk;
  learn::DoorModel door = learn::DoorModel::kExternal;
  std::string scene;  // the scene file, resolved; empty: the default scene
  int epochs = 20000;
  bool both_arms = false;  // "arms": "both" (the door task with fk or fk6), as kine learn --arm both
};

struct BatchJob {
  std::size_t index = 0;
  std::size_t character = 0, action = 0;  // into BatchPlan's lists
  int variant = 1;                        // 1 to variants
  std::uint64_t seed = 0;
  std::string out;                        // relative to the batch folder: jobs/CHARACTER/ACTION/vK
};

struct BatchPlan {
  std::string manifest;  // where it was read from, absolute
  std::string folder;    // the manifest's folder, absolute: relative paths start there
  std::uint64_t seed = 1;
  int variants = 1;
  std::vector<BatchCharacter> characters;
  std::vector<BatchAction> actions;
  std::vector<BatchJob> jobs;  // characters, then actions, then variants
};

// A job's seed: the base seed plus a hash of the character's and action's names and the
// variant, so that it depends on neither the order of the manifest nor the sharding.
std::uint64_t jobSeed(std::uint64_t base, const std::string& character, const std::string& action, int variant);

// Reads and checks a manifest: every key known and typed, every file there and readable as what
// it is (characters and scenes are read once here). Throws formats::InputError
// "manifest:line:column: expected X for "key", found Y".
BatchPlan readManifest(const std::string& path);

// DIR/jobs.json and back. readJobsFile throws InputError naming DIR/jobs.json.
nlohmann::ordered_json planToJson(const BatchPlan& plan);
std::string jobsFilePath(const std::string& dir);
BatchPlan readJobsFile(const std::string& dir);

// What the job was run from, as canonical JSON (sorted keys, no spaces): its character and
// action entries as written, its variant and seed.
std::string canonicalEntry(const BatchPlan& plan, const BatchJob& job);

// "short/door-fk/v2".
std::string jobName(const BatchPlan& plan, const BatchJob& job);

// The Biped a character entry describes (its file read now). Notes (a guessed unit) go to
// `notes` when given, else to stderr. Throws InputError naming the manifest's key.
BipedOptions loadBatchCharacter(const BatchCharacter& character, std::vector<std::string>* notes = nullptr);

}  // namespace kine::cli
