// An OBB tree query against one fitted box and against testing every triangle, on a
// 3,072-triangle bumpy sphere (radius 0.5 m) and seeded random boxes around it (half extents
// 5 to 50 cm, uniform rotations, centres in a 1.2 m cube), so that the tree's answer is the
// surface's and the single box's the hull's. Also the tree's build time.
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "kine/mesh/obb_fit.h"
#include "kine/mesh/obb_tree.h"
#include "tools/bench/bench_pairs.h"

namespace kine::bench {
namespace {

constexpr std::size_t kQueries = 4096;

TriangleMesh bumpySphere() {
  std::mt19937_64 rng(1996);
  std::uniform_real_distribution<float> bump(0.45f, 0.55f);
  const int rings = 32, sectors = 48;
  TriangleMesh m;
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const float theta = 3.14159265f * float(r) / float(rings), phi = 6.2831853f * float(s) / float(sectors);
      m.vertices.push_back(bump(rng) * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const int a = r * sectors + s, b = r * sectors + (s + 1) % sectors;
      m.triangles.push_back({a, b, a + sectors});
      m.triangles.push_back({b, b + sectors, a + sectors});
    }
  }
  return m;
}

const TriangleMesh& mesh() {
  static const TriangleMesh m = bumpySphere();
  return m;
}
const ObbTree& tree() {
  static const ObbTree t(mesh());
  return t;
}
const std::vector<Obb>& queries() {
  static const std::vector<Obb> q = [] {
    std::mt19937_64 rng(20030101);
    std::vector<Obb> out;
    for (std::size_t i = 0; i < kQueries; ++i) out.push_back(randomBox(rng));
    return out;
  }();
  return q;
}

void label(benchmark::State& state, int hits) {
  state.SetItemsProcessed(state.iterations());
  state.counters["hit_fraction"] = double(hits) / double(kQueries);
}

void BM_ObbTreeOverlaps(benchmark::State& state) {
  const ObbTree& t = tree();
  const auto& q = queries();
  const Transform pose{glm::angleAxis(0.3f, glm::vec3(0, 1, 0)), glm::vec3(0.01f, 0.0f, 0.0f)};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(overlaps(t, q[i], pose));
    i = (i + 1) & (kQueries - 1);
  }
  int hits = 0;
  for (const Obb& b : q) hits += overlaps(t, b, pose);
  label(state, hits);
  state.counters["nodes"] = double(t.nodes().size());
  state.counters["depth"] = double(t.depth());
}
BENCHMARK(BM_ObbTreeOverlaps);

// The coarse answer: the tree's boxes at depth 3 taken as solid.
void BM_ObbTreeOverlapsDepth3(benchmark::State& state) {
  const ObbTree& t = tree();
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(overlaps(t, q[i], Transform{}, 3));
    i = (i + 1) & (kQueries - 1);
  }
  int hits = 0;
  for (const Obb& b : q) hits += overlaps(t, b, Transform{}, 3);
  label(state, hits);
}
BENCHMARK(BM_ObbTreeOverlapsDepth3);

void BM_SingleFittedObbOverlaps(benchmark::State& state) {
  const Obb whole = fitTightObb(mesh().vertices);
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(overlaps(whole, q[i]));
    i = (i + 1) & (kQueries - 1);
  }
  int hits = 0;
  for (const Obb& b : q) hits += overlaps(whole, b);
  label(state, hits);
}
BENCHMARK(BM_SingleFittedObbOverlaps);

void BM_EveryTriangleOverlaps(benchmark::State& state) {
  std::vector<std::array<glm::vec3, 3>> triangles;
  for (const auto& t : mesh().triangles) {
    triangles.push_back({mesh().vertices[std::size_t(t[0])], mesh().vertices[std::size_t(t[1])], mesh().vertices[std::size_t(t[2])]});
  }
  const auto& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    bool hit = false;
    for (const auto& t : triangles) {
      if (overlaps(q[i], t)) {
        hit = true;
        break;
      }
    }
    benchmark::DoNotOptimize(hit);
    i = (i + 1) & (kQueries - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EveryTriangleOverlaps);

void BM_ObbTreeBuild(benchmark::State& state) {
  for (auto _ : state) {
    const ObbTree t(mesh());
    benchmark::DoNotOptimize(t.nodes().data());
  }
  state.counters["triangles"] = double(mesh().triangles.size());
}
BENCHMARK(BM_ObbTreeBuild)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kine::bench
