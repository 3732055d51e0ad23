// kine batch over tests/data/batch/crowd.json (8 characters x fk, ik x 3 variants = 48
// learning jobs), planned afresh each iteration and run on 1 and on 2 workers: jobs per
// minute end to end through the binary, and the speed-up of the second worker.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

namespace {

namespace fs = std::filesystem;

void BatchRunCrowd(benchmark::State& state) {
  const int workers = static_cast<int>(state.range(0));
  const fs::path dir = fs::temp_directory_path() / ("kine_batch_bench_" + std::to_string(::getpid()));
  const std::string kine = KINE_BINARY;
  const std::string plan = kine + " batch plan " + std::string(KINE_SOURCE_DIR) + "/tests/data/batch/crowd.json -o " + dir.string() + " > /dev/null";
  const std::string run = kine + " batch run " + dir.string() + " -j " + std::to_string(workers) + " > /dev/null 2>&1";
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    if (std::system(plan.c_str()) != 0) state.SkipWithError("kine batch plan failed");
    state.ResumeTiming();
    if (std::system(run.c_str()) != 0) state.SkipWithError("kine batch run failed");
  }
  state.SetItemsProcessed(state.iterations() * 48);  // items per second: jobs per second (x 60: per minute)
  fs::remove_all(dir);
}
BENCHMARK(BatchRunCrowd)->Arg(1)->Arg(2)->ArgName("workers")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
