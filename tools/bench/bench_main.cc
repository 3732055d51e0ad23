// Runs every benchmark, then prints the comparisons the project tracks: kine's OBB test
// against FCL's (ratio and disagreements on the same pairs).
#include <cstdio>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

namespace kine::bench {
int overlapDisagreements(int* overlapping);
}

namespace {
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        ns_per_iteration[r.benchmark_name()] = r.GetAdjustedRealTime() * scale(r.time_unit);
        const auto bytes = r.counters.find("bytes_per_second");
        if (bytes != r.counters.end()) bytes_per_second[r.benchmark_name()] = bytes->second.value;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> ns_per_iteration;
  std::map<std::string, double> bytes_per_second;

 private:
  static double scale(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond: return 1.0;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1.0;
  }
};
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& t = reporter.ns_per_iteration;
  if (t.count("BM_KineOverlaps") && t.count("BM_FclObbOverlap")) {
    int overlapping = 0;
    const int disagreements = kine::bench::overlapDisagreements(&overlapping);
    std::printf("\nOBB overlap, 4096 seeded random pairs (%d overlapping):\n", overlapping);
    std::printf("  kine::overlaps          %8.2f ns/pair\n", t.at("BM_KineOverlaps"));
    std::printf("  fcl::OBB<double>::overlap %6.2f ns/pair\n", t.at("BM_FclObbOverlap"));
    std::printf("  speed-up %.2fx, disagreements %d\n", t.at("BM_FclObbOverlap") / t.at("BM_KineOverlaps"), disagreements);
  }
  const auto& rate = reporter.bytes_per_second;
  if (t.count("BM_BvhWrite/iterations:3/real_time") && rate.count("BM_BvhWrite/iterations:3/real_time")) {
    std::printf("BVH, 100,000 frames written to a file: %.0f ms, %.0f MB/s\n", t.at("BM_BvhWrite/iterations:3/real_time") / 1e6,
                rate.at("BM_BvhWrite/iterations:3/real_time") / 1e6);
  }
  if (t.count("BM_BvhRead/iterations:3/real_time") && t.count("BM_AssimpBvhImport/iterations:3")) {
    std::printf("BVH, 100,000 frames: our read %.0f ms, Assimp's import %.0f ms: ours %.1fx faster\n",
                t.at("BM_BvhRead/iterations:3/real_time") / 1e6, t.at("BM_AssimpBvhImport/iterations:3") / 1e6,
                t.at("BM_AssimpBvhImport/iterations:3") / t.at("BM_BvhRead/iterations:3/real_time"));
  }
  if (t.count("BM_BipedForwardKinematics")) {
    std::printf("Full-body FK pass (default Biped): %.1f ns\n", t.at("BM_BipedForwardKinematics"));
  }
  benchmark::Shutdown();
  return 0;
}
