// Environment steps per second per control (memoised, as training runs them; a memo miss
// costs one state evaluation: FK, body boxes, SAT against the scene), and a full `learn` per
// control with its peak memory.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "kine/biped.h"
#include "learn/door_scene.h"
#include "learn/trainer.h"
#include "learn/door_task.h"

namespace kine::bench {

namespace {
const learn::DoorTask& task(learn::Control c) {
  static const Skeleton biped = makeBiped();
  auto with = [](learn::Control control) {
    learn::DoorTaskOptions o;
    o.control = control;
    return o;
  };
  static const learn::DoorTask fk(biped, with(learn::Control::kFk)), ik(biped, with(learn::Control::kIk)),
      fk6(biped, with(learn::Control::kFk6));
  return c == learn::Control::kFk ? fk : c == learn::Control::kIk ? ik : fk6;
}

// Random walks from the start: legal moves continue, terminal ones restart.
void stepLoop(benchmark::State& state, learn::Control c) {
  const learn::DoorTask& t = task(c);
  learn::TaskData data(t);
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> action(0, t.actionCount() - 1);
  learn::StateIndex s = learn::reset(t, data, t.startState());
  for (auto _ : state) {
    const learn::StepResult r = learn::step(t, data, s, action(rng));
    s = r.terminal ? learn::reset(t, data, t.startState()) : r.next;
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
}  // namespace

static void BM_StepMemoised(benchmark::State& state) { stepLoop(state, static_cast<learn::Control>(state.range(0))); }
BENCHMARK(BM_StepMemoised)->Arg(0)->Arg(1)->Arg(2)->ArgName("fk0_ik1_fk6_2");

// Evaluating a state from scratch (what a memo miss costs).
static void BM_EvaluateState(benchmark::State& state) {
  const learn::DoorTask& t = task(static_cast<learn::Control>(state.range(0)));
  learn::TaskData data(t);
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<int> any(0, t.stateCount() - 1);
  for (auto _ : state) benchmark::DoNotOptimize(learn::evaluateState(t, data, any(rng), false));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateState)->Arg(0)->Arg(1)->Arg(2)->ArgName("fk0_ik1_fk6_2");

namespace {
// Learns `t` with seed 1 in every iteration; epochs and length of the solution as counters.
void learnLoop(benchmark::State& state, const learn::DoorTask& t) {
  learn::TrainingOptions o;
  o.seed = 1;
  int epochs = 0, length = 0;
  for (auto _ : state) {
    const learn::TrainingResult r = learn::train(t, o);
    epochs = r.epochs_to_solution;
    length = r.solution_length;
    if (!r.solved) state.SkipWithError("not solved");
  }
  state.counters["epochs"] = epochs;
  state.counters["length"] = length;
}
}  // namespace

static void BM_Learn(benchmark::State& state) {
  learnLoop(state, task(static_cast<learn::Control>(state.range(0))));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_Learn)->Arg(0)->Arg(1)->Arg(2)->ArgName("fk0_ik1_fk6_2")->Unit(benchmark::kMillisecond)->Iterations(3);

// What the clean-motion guarantee costs: learning with every frame the bake plays between two
// states checked (the default) against the states only (check_frames false, as before).
static void BM_LearnFrameCheck(benchmark::State& state) {
  static const Skeleton biped = makeBiped();
  learn::DoorTaskOptions o;
  o.control = static_cast<learn::Control>(state.range(0));
  o.check_frames = state.range(1) != 0;
  const learn::DoorTask t(biped, o);
  learnLoop(state, t);
}
BENCHMARK(BM_LearnFrameCheck)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->ArgNames({"fk0_ik1_fk6_2", "frames"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// fk6 with the dense table against the sparse one: the same run (same seed, same solution),
// its time and the table's memory.
static void BM_LearnFk6Table(benchmark::State& state) {
  const learn::DoorTask& t = task(learn::Control::kFk6);
  learn::TrainingOptions o;
  o.seed = 1;
  o.table = state.range(0) == 0 ? learn::TableKind::kDense : learn::TableKind::kSparse;
  std::size_t bytes = 0, rows = 0;
  for (auto _ : state) {
    const learn::TrainingResult r = learn::train(t, o);
    bytes = r.q_bytes;
    rows = r.q_rows;
    if (!r.solved) state.SkipWithError("not solved");
  }
  state.counters["q_MB"] = static_cast<double>(bytes) / (1024.0 * 1024.0);
  state.counters["q_rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_LearnFk6Table)->Arg(0)->Arg(1)->ArgName("dense0_sparse1")->Unit(benchmark::kMillisecond)->Iterations(3);

// Both arms under fk6 (TaskOptions::both_arms): 4.5 x 10^11 nominal states, 22 actions, the
// door task solved in sparse memory (Q table and memos hold the states visited only). Seed 2
// within 200,000 epochs; the default 20,000 epochs do not suffice.
static void BM_LearnTwoArmFk6(benchmark::State& state) {
  static const Skeleton biped = makeBiped();
  learn::DoorTaskOptions options;
  options.control = learn::Control::kFk6;
  options.both_arms = true;
  static const learn::DoorTask t(biped, options);
  learn::TrainingOptions o;
  o.seed = static_cast<std::uint64_t>(state.range(0));
  o.max_epochs = 200000;
  learn::TrainingResult r;
  for (auto _ : state) {
    r = learn::train(t, o);
    if (!r.solved) state.SkipWithError("not solved");
  }
  state.counters["states_M"] = static_cast<double>(t.stateCount()) / 1e6;
  state.counters["epochs"] = r.epochs_to_solution;
  state.counters["length"] = r.solution_length;
  state.counters["visited"] = static_cast<double>(r.states_visited);
  state.counters["q_MB"] = static_cast<double>(r.q_bytes) / (1024.0 * 1024.0);
  state.counters["memo_MB"] = static_cast<double>(r.memo_bytes) / (1024.0 * 1024.0);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_LearnTwoArmFk6)->Arg(1)->Arg(2)->ArgName("seed")->Unit(benchmark::kMillisecond)->Iterations(1);


// A door that swings toward the character, pulled open (knob at 1.1 m): a held state's
// evaluation (IK onto the knob, the door at the hand's angle, the rest of the swing checked
// every 5 degrees), and a full `learn` for fk and ik.
namespace {
const learn::DoorTask& pulledTask(learn::Control c) {
  static const Skeleton biped = makeBiped();
  auto make = [](learn::Control control) {
    learn::DoorTaskOptions o;
    o.control = control;
    learn::DoorSceneOptions scene;
    scene.swing_toward = true;
    scene.knob_height = 1.1f;
    return learn::DoorTask(biped, o, scene);
  };
  static const learn::DoorTask fk = make(learn::Control::kFk), ik = make(learn::Control::kIk);
  return c == learn::Control::kFk ? fk : ik;
}
}  // namespace

static void BM_EvaluateHeldState(benchmark::State& state) {
  const learn::DoorTask& t = pulledTask(static_cast<learn::Control>(state.range(0)));
  learn::TaskData data(t);
  std::mt19937_64 rng(7);
  std::vector<learn::StateIndex> held;
  for (learn::StateIndex s = 0; s < t.stateCount(); ++s) {
    if (t.doorLevel(s) == 1 && !t.space().forbidden(s)) held.push_back(s);
  }
  std::uniform_int_distribution<std::size_t> any(0, held.size() - 1);
  for (auto _ : state) benchmark::DoNotOptimize(learn::evaluateState(t, data, held[any(rng)], true));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateHeldState)->Arg(0)->Arg(1)->ArgName("fk0_ik1");

static void BM_LearnPulledDoor(benchmark::State& state) { learnLoop(state, pulledTask(static_cast<learn::Control>(state.range(0)))); }
BENCHMARK(BM_LearnPulledDoor)->Arg(0)->Arg(1)->ArgName("fk0_ik1")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace kine::bench
