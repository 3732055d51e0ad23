// Training: each control solves with fixed seeds, runs are deterministic, variants differ,
// and solutions survive re-simulation from scratch.
#include "learn/trainer.h"
#include "learn/door_task.h"

#include <gtest/gtest.h>

#include "kine/biped.h"

namespace kine::learn {
namespace {

DoorTask makeTask(Control control) {
  DoorTaskOptions o;
  o.control = control;
  return DoorTask(makeBiped(), o);
}

void expectSolved(const DoorTask& task, std::uint64_t seed) {
  TrainingOptions o;
  o.seed = seed;
  const TrainingResult r = train(task, o);
  ASSERT_TRUE(r.solved) << controlName(task.options().control) << " seed " << seed;
  EXPECT_GT(r.epochs_to_solution, 0);
  EXPECT_EQ(r.solution_length, static_cast<int>(r.solution.actions.size()));
  std::string why;
  EXPECT_TRUE(validateSolution(task, r.solution.actions, &why)) << why;
  // Never shorter than the breadth-first optimum.
  const Solution best = shortestSolution(task);
  EXPECT_GE(r.solution_length, static_cast<int>(best.actions.size()));
  EXPECT_EQ(static_cast<int>(r.curve.size()), r.epochs_run);
  EXPECT_EQ(r.curve.back().greedy_length, r.solution_length);
}

TEST(Training, FkSolves) {
  const DoorTask task = makeTask(Control::kFk);
  for (std::uint64_t seed : {1, 2, 3}) expectSolved(task, seed);
}

TEST(Training, IkSolves) {
  const DoorTask task = makeTask(Control::kIk);
  for (std::uint64_t seed : {1, 2}) expectSolved(task, seed);
}

// fk6's 2.1 million states: the sparse table (auto's choice) learns exactly what the dense
// one does, same seed, same solution, same values, in a fraction of the memory.
TEST(Training, Fk6LearnsTheSameWithASparseTable) {
  const DoorTask task = makeTask(Control::kFk6);
  TrainingOptions o;
  o.seed = 1;
  o.table = TableKind::kDense;
  const TrainingResult dense = train(task, o);
  o.table = TableKind::kAuto;
  const TrainingResult sparse = train(task, o);
  ASSERT_TRUE(dense.solved);
  EXPECT_FALSE(dense.q_sparse);
  EXPECT_TRUE(sparse.q_sparse);
  EXPECT_EQ(sparse.solution.actions, dense.solution.actions);
  EXPECT_EQ(sparse.epochs_to_solution, dense.epochs_to_solution);
  EXPECT_EQ(sparse.q_hash, dense.q_hash);
  EXPECT_LT(sparse.q_bytes * 10, dense.q_bytes);
}

TEST(Training, Fk6SolvesWithRandomStarts) {
  const DoorTask task = makeTask(Control::kFk6);
  TrainingOptions o;
  o.seed = 1;
  const TrainingResult r = train(task, o);
  ASSERT_TRUE(r.solved);
  EXPECT_GT(r.epochs_to_solution, 500);  // the first 500 epochs start in random states
  EXPECT_TRUE(validateSolution(task, r.solution.actions));
  // Above 64 MB dense, so sparse (auto): a row per state acted from, every one of them visited.
  EXPECT_TRUE(r.q_sparse);
  EXPECT_LE(r.q_rows, r.states_visited + 1);
}

TEST(Training, SameSeedSameTableDifferentSeedStillValid) {
  const DoorTask task = makeTask(Control::kFk);
  TrainingOptions o;
  o.seed = 7;
  const TrainingResult a = train(task, o), b = train(task, o);
  EXPECT_EQ(a.q_hash, b.q_hash);
  EXPECT_EQ(a.solution.actions, b.solution.actions);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) EXPECT_EQ(a.curve[k].actions, b.curve[k].actions);
  o.seed = 8;
  const TrainingResult c = train(task, o);
  EXPECT_NE(c.q_hash, a.q_hash);
  EXPECT_TRUE(c.solved);
  EXPECT_TRUE(validateSolution(task, c.solution.actions));
}

TEST(Training, CurveRisesFromEarlyFailuresThenSettles) {
  const DoorTask task = makeTask(Control::kFk);
  TrainingOptions o;
  o.seed = 1;
  const TrainingResult r = train(task, o);
  ASSERT_TRUE(r.solved);
  // Early epochs end quickly in illegal moves; the average then climbs above its start.
  const double first = r.curve[o.average_window - 1].average;
  double peak = 0;
  for (const CurvePoint& p : r.curve) peak = std::max(peak, p.average);
  EXPECT_GT(peak, first);
  EXPECT_LT(r.curve.front().actions, 2 * r.solution_length + 10);
}

TEST(Training, VariantsAreDistinctAndValid) {
  const DoorTask task = makeTask(Control::kFk);
  TrainingOptions o;
  o.seed = 1;
  const std::vector<TrainingResult> v = learnVariants(task, o, 3);
  ASSERT_EQ(v.size(), 3u);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_TRUE(validateSolution(task, v[i].solution.actions)) << i;
    for (std::size_t j = i + 1; j < v.size(); ++j) {
      EXPECT_NE(v[i].solution.actions, v[j].solution.actions);
      EXPECT_GT(editDistance(v[i].solution.actions, v[j].solution.actions), 0);
    }
  }
}

TEST(Training, UnsolvedWithinTheEpochLimitSaysSo) {
  const DoorTask task = makeTask(Control::kIk);
  TrainingOptions o;
  o.max_epochs = 3;
  const TrainingResult r = train(task, o);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.epochs_run, 3);
  EXPECT_EQ(r.curve.size(), 3u);
}

// A long run's curve is thinned, not grown without bound: past kMaxCurvePoints it keeps every
// 2nd, then every 4th epoch, and the last. Counted by hand for 250,001 epochs: epochs 4, 8,
// ..., 250,000 (62,500 points) and 250,001.
TEST(Training, ALongRunKeepsABoundedEvenlyThinnedCurve) {
  const DoorTask task = makeTask(Control::kIk);
  TrainingOptions o;
  o.max_epochs = 250'001;
  o.step_cap = 1;  // never reaches the door: the run goes to its limit
  o.stable_epochs = kMaxEpochs;
  const TrainingResult r = train(task, o);
  ASSERT_FALSE(r.solved);
  EXPECT_EQ(r.epochs_run, 250'001);
  ASSERT_EQ(r.curve.size(), 62'501u);
  EXPECT_LE(r.curve.size(), kMaxCurvePoints);
  for (std::size_t k = 0; k + 1 < r.curve.size(); ++k) ASSERT_EQ(r.curve[k].epoch, static_cast<int>(4 * (k + 1))) << k;
  EXPECT_EQ(r.curve.back().epoch, 250'001);
  EXPECT_EQ(r.curve.back().actions, 1);
}

TEST(Training, EditDistanceMatchesHandValues) {
  EXPECT_EQ(editDistance({1, 2, 3}, {1, 2, 3}), 0);
  EXPECT_EQ(editDistance({1, 2, 3}, {1, 3}), 1);
  EXPECT_EQ(editDistance({}, {4, 4}), 2);
  EXPECT_EQ(editDistance({1, 2, 3, 4}, {2, 1, 3, 5}), 3);
}

TEST(Training, BadOptionsAreRejected) {
  TrainingOptions o;
  o.max_epochs = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.gamma = 1.0f;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  EXPECT_THROW(learnVariants(makeTask(Control::kFk), o, 0), std::invalid_argument);
}

TEST(TrainingOptions, RandomStartsDefaultPerControlInOnePlace) {
  TrainingOptions o;
  EXPECT_EQ(resolved(o, Control::kFk6).random_start_epochs, 500);
  EXPECT_EQ(resolved(o, Control::kFk).random_start_epochs, 0);
  EXPECT_EQ(resolved(o, Control::kIk).random_start_epochs, 0);
  o.random_start_epochs = 12;
  EXPECT_EQ(resolved(o, Control::kFk6).random_start_epochs, 12);
}

}  // namespace
}  // namespace kine::learn
