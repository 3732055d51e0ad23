// Running a planned batch (DIR/jobs.json): each job is one `kine learn` of one variant, run on a
// pool of worker threads; a finished job leaves DIR/<out>/done.json holding the hash of its
// inputs and the size and hash of each file it wrote, and a later run skips it while those
// still match. Also what `kine batch status`
// and `kine batch slurm` need: the hash, the markers, the sbatch script.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tools/batch_manifest.h"

namespace kine::cli {

struct BatchRunOptions {
  int workers = 0;                     // 0: the CPUs this process may run on
  int shard = 0, shards = 1;           // the jobs whose index % shards == shard
  std::optional<std::size_t> index;    // only this job
  bool json = false;
};

// Returns the exit status: 0 every selected job solved, 1 one failed (listed at the end).
// Throws, before any job runs: BatchBusyError when another command holds the folder's lock
// (tools/batch_lock.h: a run of every job holds it alone, --shard and --index runs share it),
// formats::InputError for a bad DIR/jobs.json, std::invalid_argument for a bad option (an
// --index past the last job).
int runBatch(const std::string& dir, const BatchRunOptions& options);

// Where each job of a plan stands, as `status` counts and `merge` takes them: done (its marker
// holds the hash of its inputs as they are now, every output it records is there with the
// size and SHA-256 it records, and it says solved), failed (the same, but it says otherwise),
// pending (no marker, inputs changed since it ran, or an output that is not what it wrote).
struct BatchJobState {
  enum Kind { kDone, kFailed, kPending } kind = kPending;
  std::string result;             // the marker's result (solved, not solved, unsolvable); empty without one
  std::string inputs_hash;        // the hash of the job's inputs now
  int solution_length = -1;       // from the marker; -1 when it has none
  bool inputs_changed = false;    // pending with a marker of other inputs
  std::string outputs_problem;    // pending with a current marker: which output, and what is wrong with it
  std::string action_sha256;      // done or failed: the SHA-256 of action.json its marker records
};
std::vector<BatchJobState> batchJobStates(const std::string& dir, const BatchPlan& plan);
// Why a pending job is pending, as " (...)" for a message; empty when it never ran.
std::string pendingReason(const BatchJobState& state);

// The name of a job's marker in its folder ("done.json") and the files a job writes there.
const char* batchMarkerName();

// "kine batch status DIR": counts of done, failed and pending jobs.
int printBatchStatus(const std::string& dir, bool json);

struct SlurmScriptOptions {
  std::string partition;  // empty: the cluster's default
  int array_max = 0;      // at most this many array tasks at once; 0: no limit
};
// Writes DIR/batch.sbatch and returns its path.
std::string writeSlurmScript(const std::string& dir, const SlurmScriptOptions& options);

// The largest array index sbatch takes by default (MaxArraySize 1001); a larger batch is cut
// into this many shards, one per array task.
inline constexpr std::size_t kMaxSlurmArrayTasks = 1000;

// The CPUs this process may run on (its affinity mask: what Slurm or taskset gave it).
int availableCpus();

}  // namespace kine::cli
