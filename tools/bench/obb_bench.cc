// kine::overlaps against FCL's OBB<double>::overlap on the same seeded random pairs.
#include <benchmark/benchmark.h>
#include <fcl/math/bv/OBB.h>

#include "kine/detail/obb_portable.h"
#include "tools/bench/bench_pairs.h"

namespace kine::bench {

constexpr std::size_t kPairs = 4096;
constexpr std::uint64_t kSeed = 20030101;

const std::vector<BoxPair>& pairs() {
  static const std::vector<BoxPair> p = randomPairs(kPairs, kSeed);
  return p;
}

fcl::OBB<double> toFcl(const Obb& b) {
  fcl::OBB<double> o;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) o.axis(r, c) = b.axes[c][r];
  }
  o.To = fcl::Vector3<double>(b.center.x, b.center.y, b.center.z);
  o.extent = fcl::Vector3<double>(b.half_extents.x, b.half_extents.y, b.half_extents.z);
  return o;
}

const std::vector<std::pair<fcl::OBB<double>, fcl::OBB<double>>>& fclPairs() {
  static const auto p = [] {
    std::vector<std::pair<fcl::OBB<double>, fcl::OBB<double>>> out;
    for (const BoxPair& q : pairs()) out.emplace_back(toFcl(q.a), toFcl(q.b));
    return out;
  }();
  return p;
}

// Counted once, printed by bench_main.
int overlapDisagreements(int* overlapping) {
  int disagreements = 0, hits = 0;
  for (std::size_t i = 0; i < kPairs; ++i) {
    const bool ours = overlaps(pairs()[i].a, pairs()[i].b);
    const bool theirs = fclPairs()[i].first.overlap(fclPairs()[i].second);
    disagreements += ours != theirs;
    hits += ours;
  }
  if (overlapping) *overlapping = hits;
  return disagreements;
}

static void BM_KineOverlaps(benchmark::State& state) {
  const std::vector<BoxPair>& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(overlaps(p[i].a, p[i].b));
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KineOverlaps);

static void BM_FclObbOverlap(benchmark::State& state) {
  const auto& p = fclPairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p[i].first.overlap(p[i].second));
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FclObbOverlap);

}  // namespace kine::bench
namespace kine::bench {
// One pair over and over: the branch predictor learns it, so this is the cost of each exit
// path on its own (pair 4 separates on a's face axes, pair 0 overlaps and runs all 15 tests).
static void BM_KineOverlapsRepeatedPair(benchmark::State& state) {
  const BoxPair& p = pairs()[static_cast<std::size_t>(state.range(0))];
  for (auto _ : state) benchmark::DoNotOptimize(overlaps(p.a, p.b));
  state.SetLabel(overlaps(p.a, p.b) ? "overlapping" : "separated");
}
BENCHMARK(BM_KineOverlapsRepeatedPair)->Arg(0)->Arg(4);

// The scalar fallback used where SSE is not available.
static void BM_KineOverlapsPortable(benchmark::State& state) {
  const std::vector<BoxPair>& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(detail::overlapsPortable(p[i].a, p[i].b));
    i = (i + 1) & (kPairs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KineOverlapsPortable);
}  // namespace kine::bench
