// A full-body forward-kinematics pass on the default Biped, and one with DOF angles applied.
#include <random>

#include <benchmark/benchmark.h>

#include "kine/biped.h"
#include "kine/fk.h"

namespace kine::bench {

static void BM_BipedForwardKinematics(benchmark::State& state) {
  const Skeleton skeleton = makeBiped();
  Pose pose(skeleton);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-0.5f, 0.5f);
  std::vector<float> angles(skeleton.dofCount());
  for (float& a : angles) a = angle(rng);
  applyDofAngles(skeleton, angles, pose);
  for (auto _ : state) {
    forwardKinematics(skeleton, pose);
    benchmark::DoNotOptimize(pose.world.data());
    benchmark::ClobberMemory();
  }
  state.counters["joints"] = skeleton.jointCount();
}
BENCHMARK(BM_BipedForwardKinematics);

static void BM_BipedAnglesAndForwardKinematics(benchmark::State& state) {
  const Skeleton skeleton = makeBiped();
  Pose pose(skeleton);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-0.5f, 0.5f);
  std::vector<float> angles(skeleton.dofCount());
  for (float& a : angles) a = angle(rng);
  for (auto _ : state) {
    applyDofAngles(skeleton, angles, pose);
    forwardKinematics(skeleton, pose);
    benchmark::DoNotOptimize(pose.world.data());
    benchmark::ClobberMemory();
  }
  state.counters["dofs"] = skeleton.dofCount();
}
BENCHMARK(BM_BipedAnglesAndForwardKinematics);

}  // namespace kine::bench
