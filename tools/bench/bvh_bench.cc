// BVH write and read throughput on a 100,000-frame clip of the Biped, and Assimp's import
// of the same text for comparison (bench_main prints the ratio).
#include <filesystem>
#include <fstream>
#include <random>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include "formats/bvh.h"
#include "kine/biped.h"

namespace kine::bench {

namespace {
constexpr int kFrames = 100000;

const Skeleton& biped() {
  static const Skeleton s = makeBiped();
  return s;
}

const MotionClip& clip() {
  static const MotionClip c = [] {
    const Skeleton& s = biped();
    RawClip m = makeRestClip(s, kFrames, 1.0f / 30.0f);
    std::mt19937_64 rng(11);
    std::normal_distribution<float> n(0.0f, 0.3f);
    for (int f = 0; f < kFrames; ++f) {
      for (int j = 0; j < s.jointCount(); ++j) m.rotation(f, j) = glm::normalize(glm::quat(1.0f, n(rng), n(rng), n(rng)));
      m.translation(f, 0) = glm::vec3(n(rng), 0.9f, 0.001f * f);
    }
    return buildClip(s, std::move(m));
  }();
  return c;
}

const std::string& text() {
  static const std::string t = formats::writeBvh(biped(), clip());
  return t;
}
}  // namespace

// Writing the file as kine export does: streamed to a file, never whole in memory.
static void BM_BvhWrite(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() / "kine_bench_write.bvh").string();
  for (auto _ : state) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    formats::writeBvh(out, biped(), clip());
  }
  const auto bytes = std::filesystem::file_size(path);
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_BvhWrite)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();  // two threads: wall time

// Into one string in memory: the 89 MB of fresh pages it touches cost a good part of the time
// on this machine.
static void BM_BvhWriteToString(benchmark::State& state) {
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string t = formats::writeBvh(biped(), clip());
    bytes = t.size();
    benchmark::DoNotOptimize(t.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}
BENCHMARK(BM_BvhWriteToString)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

static void BM_BvhRead(benchmark::State& state) {
  const std::string& t = text();
  for (auto _ : state) {
    const formats::BvhAnimation a = formats::toAnimation(formats::parseBvh(t, "bench.bvh"), {0.01, false});
    benchmark::DoNotOptimize(&a.clip.rotation(0, 0));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(t.size()) * state.iterations());
}
BENCHMARK(BM_BvhRead)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

static void BM_AssimpBvhImport(benchmark::State& state) {
  const std::string& t = text();
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(t.data(), t.size(), 0, "bvh");
    if (!scene) state.SkipWithError(importer.GetErrorString());
    benchmark::DoNotOptimize(scene);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(t.size()) * state.iterations());
}
BENCHMARK(BM_AssimpBvhImport)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace kine::bench
