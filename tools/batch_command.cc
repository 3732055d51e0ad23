// `kine batch plan|run|slurm|status|merge`: many learning jobs (characters x actions x variants) from
// one manifest, run on every core here or as a Slurm job array (docs/batch.md).
#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>

#include "formats/atomic_file.h"
#include "tools/batch_lock.h"
#include "tools/batch_manifest.h"
#include "tools/batch_merge.h"
#include "tools/batch_run.h"
#include "tools/commands.h"
#include "tools/output_path.h"

namespace kine::cli {

namespace {

struct BatchArgs {
  std::string manifest, dir, library;
  BatchRunOptions run;
  std::string shard;
  long long index = -1;
  SlurmScriptOptions slurm;
  bool json = false;
};

// "I/N" with 0 <= I < N.
bool parseShard(const std::string& text, int& shard, int& shards) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  const auto number = [](std::string_view s, int& out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
  };
  return number(std::string_view(text).substr(0, slash), shard) && number(std::string_view(text).substr(slash + 1), shards) && shards >= 1 &&
         shards <= 1'000'000 && shard >= 0 && shard < shards;
}

std::string plural(std::size_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

}  // namespace

Runner addBatchCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("batch", "Many learning jobs at once (characters x actions x variants), here or on a Slurm cluster");
  cmd->require_subcommand(1);
  auto a = std::make_shared<BatchArgs>();

  CLI::App* plan = cmd->add_subcommand("plan", "Expand a manifest into numbered jobs, written to DIR/jobs.json");
  plan->add_option("manifest", a->manifest, "The manifest (JSON, docs/batch.md)")->required();
  plan->add_option("-o,--out", a->dir, "The batch folder: jobs.json, and each job's outputs under jobs/")->required();

  CLI::App* run = cmd->add_subcommand("run", "Run the jobs of DIR not done yet, on a pool of worker threads");
  run->add_option("dir", a->dir, "The batch folder (kine batch plan's -o)")->required();
  run->add_option("-j,--jobs", a->run.workers, "Worker threads, 1 to 1024 (default: the CPUs this process may use)")->check(integerIn(1, 1024));
  CLI::Option* shard = run->add_option("--shard", a->shard, "Only the jobs whose index % N is I, given as I/N (0 <= I < N)");
  run->add_option("--index", a->index, "Only job K (0 to jobs - 1): one array task of kine batch slurm's script")
      ->check(integerIn(0, static_cast<long long>(kMaxBatchJobs)))
      ->excludes(shard);
  run->add_flag("--json", a->run.json, "Print a JSON summary on stdout (each job's result, time and heap peak)");

  CLI::App* slurm = cmd->add_subcommand("slurm", "Write DIR/batch.sbatch: the jobs as a Slurm job array, one array task per job");
  slurm->add_option("dir", a->dir, "The batch folder (kine batch plan's -o)")->required();
  slurm->add_option("--partition", a->slurm.partition, "Slurm partition (default: the cluster's default)");
  slurm->add_option("--array-max", a->slurm.array_max, "At most N array tasks running at once, 1 to 100000 (default: no limit)")
      ->check(integerIn(1, 100000));

  CLI::App* status = cmd->add_subcommand("status", "Count the jobs of DIR that are done, failed and pending");
  status->add_option("dir", a->dir, "The batch folder (kine batch plan's -o)")->required();
  status->add_flag("--json", a->json, "Print {\"jobs\", \"done\", \"failed\", \"pending\", ...} on stdout");

  CLI::App* merge = cmd->add_subcommand("merge", "Gather the finished jobs of DIR into a library for kine crowd: their action.json files and an index");
  merge->add_option("dir", a->dir, "The batch folder (kine batch plan's -o)")->required();
  merge->add_option("-o,--out", a->library, "The library folder: library.json and a copy of each finished job's action.json")->required();

  return [a, plan, run, slurm, status, merge]() {
    if (merge->parsed()) {
      checkOutputsAreNotInputs("-o", {a->library + "/" + kLibraryIndexName}, {jobsFilePath(a->dir)});
      return mergeBatch(a->dir, a->library);
    }
    if (plan->parsed()) {
      const BatchPlan p = readManifest(a->manifest);
      const std::string jobs = jobsFilePath(a->dir);
      checkOutputsAreNotInputs("-o", {jobs}, {a->manifest});
      std::error_code ec;
      std::filesystem::create_directories(a->dir, ec);
      if (ec) throw OutputError("cannot write to " + a->dir + ": " + ec.message());
      const BatchLock lock = BatchLock::take(batchLockPath(a->dir), BatchLock::Mode::kExclusive,
                                             "a kine batch command is using " + a->dir + "; jobs.json was not written (plan when it has ended)");
      formats::writeFileAtomically(jobs, planToJson(p).dump(2) + "\n");
      std::cout << "kine batch plan: " << plural(p.jobs.size(), "job") << " (" << plural(p.characters.size(), "character") << " x "
                << plural(p.actions.size(), "action") << " x " << plural(static_cast<std::size_t>(p.variants), "variant") << ") in " << jobs
                << "\n";
      return kExitOk;
    }
    if (run->parsed()) {
      if (!a->shard.empty() && !parseShard(a->shard, a->run.shard, a->run.shards)) {
        throw std::invalid_argument("--shard: expected I/N with 0 <= I < N, got '" + a->shard + "'");
      }
      if (a->index >= 0) a->run.index = static_cast<std::size_t>(a->index);
      return runBatch(a->dir, a->run);
    }
    if (slurm->parsed()) {
      const std::string path = writeSlurmScript(a->dir, a->slurm);
      const BatchPlan p = readJobsFile(a->dir);
      std::cout << "kine batch slurm: wrote " << path << ": " << plural(p.jobs.size(), "job") << " as "
                << plural(std::min(p.jobs.size(), kMaxSlurmArrayTasks), "array task");
      if (a->slurm.array_max > 0) std::cout << ", at most " << a->slurm.array_max << " at once";
      std::cout << "; submit with: sbatch " << path << "\n";
      return kExitOk;
    }
    return printBatchStatus(a->dir, a->json);
  };
}

}  // namespace kine::cli
