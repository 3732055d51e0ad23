// The door task with both arms driven (TaskOptions::both_arms): the state space is the
// product of both arms' joint ranges and the walk (past 2^31 states for fk6, so 64-bit
// indices), either palm on the knob unlatches the door, the breadth-first search is bounded,
// and learning solves the fk control.
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/rig/biped_names.h"
#include "learn/door_task.h"
#include "learn/trainer.h"

namespace kine::learn {
namespace {

DoorTaskOptions oneArm(Control control) {
  DoorTaskOptions o;
  o.control = control;
  return o;
}

DoorTaskOptions twoArms(Control control) {
  DoorTaskOptions o = oneArm(control);
  o.both_arms = true;
  return o;
}

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

int actionNamed(const Task& task, const std::string& name) {
  for (int a = 0; a < task.actionCount(); ++a) {
    if (task.action(a).name == name) return a;
  }
  ADD_FAILURE() << "no action " << name;
  return 0;
}

std::vector<int> actionsNamed(const Task& task, const std::vector<std::string>& names) {
  std::vector<int> actions;
  for (const std::string& n : names) actions.push_back(actionNamed(task, n));
  return actions;
}

// The product of the joint counts, from the skeleton's limits: one value per step inside each
// DOF's range (the grid through the anchor) plus a forbidden value past each end.
StateIndex jointValues(const Skeleton& s, int joint, const char* dof, double anchorDegrees, double step) {
  for (const Dof& d : s.dofs(joint)) {
    if (d.name != dof) continue;
    const double lo = d.min_radians * kDegreesPerRadian, hi = d.max_radians * kDegreesPerRadian;
    int inside = 0;
    // The limits are float radians: a limit on the grid (90 degrees) may read 89.99999.
    for (double v = anchorDegrees - 720.0; v <= 720.0; v += step) inside += v >= lo - 1e-3 && v <= hi + 1e-3;
    return inside + 2;
  }
  ADD_FAILURE() << "no DOF " << dof;
  return 1;
}

TEST(DoorTaskTwoArms, TheSpaceIsBothArmsAndTheWalk) {
  const Skeleton biped = makeBiped();
  const DoorTask one(biped, oneArm(Control::kFk6));
  const DoorTask two(biped, twoArms(Control::kFk6));
  StateIndex expected = 1;
  for (Side side : {Side::kRight, Side::kLeft}) {
    const TwoBoneChain arm = armChain(biped, side, "Bip01");
    double abductionMin = 0.0;  // the abduction grid runs from its lower limit (the arm hanging)
    for (const Dof& d : biped.dofs(arm.upper)) {
      if (d.name == "abduction") abductionMin = d.min_radians;
    }
    expected *= jointValues(biped, arm.upper, "abduction", abductionMin * kDegreesPerRadian, 20.0) *
                jointValues(biped, arm.upper, "flexion", 0.0, 20.0) * jointValues(biped, arm.middle, "flexion", 0.0, 20.0) *
                jointValues(biped, arm.upper, "twist", 0.0, 20.0) * jointValues(biped, arm.end, "flexion", 0.0, 20.0);
  }
  expected *= two.space().dimension(two.walkDimension()).count;
  EXPECT_EQ(two.stateCount(), expected);
  EXPECT_GT(two.stateCount(), StateIndex{1} << 31);
  EXPECT_GT(two.stateCount(), StateIndex{300'000'000'000});
  // One arm's joint values times the other's: the one-arm space squared over its walk.
  const StateIndex walk = one.space().dimension(one.walkDimension()).count;
  EXPECT_EQ(two.stateCount(), one.stateCount() / walk * (one.stateCount() / walk) * walk);
  // 5 joints per arm, +/- each, and the walk's two.
  EXPECT_EQ(two.actionCount(), 22);
  EXPECT_EQ(DoorTask(biped, twoArms(Control::kFk)).actionCount(), 14);
  EXPECT_EQ(two.space().dimension(0).name, "right arm up/down");
  EXPECT_EQ(two.space().dimension(5).name, "left arm up/down");
  EXPECT_EQ(two.action(10).name, "left arm up");
  // The one-arm names are the paper's, unchanged.
  EXPECT_EQ(one.space().dimension(0).name, "arm up/down");
  EXPECT_EQ(one.action(0).name, "arm up");
}

TEST(DoorTaskTwoArms, StateIndicesPast2To31RoundTrip) {
  const DoorTask task(makeBiped(), twoArms(Control::kFk6));
  const StateSpace& space = task.space();
  std::vector<int> coords(space.dimensionCount()), back(space.dimensionCount());
  std::mt19937_64 rng(11);
  int above = 0;
  for (int k = 0; k < 1000; ++k) {
    for (int d = 0; d < space.dimensionCount(); ++d) coords[d] = std::uniform_int_distribution<int>(0, space.dimension(d).count - 1)(rng);
    const StateIndex s = space.pack(coords);
    ASSERT_GE(s, 0);
    ASSERT_LT(s, space.size());
    above += s > (StateIndex{1} << 31);
    space.unpack(s, back);
    ASSERT_EQ(back, coords) << "sample " << k << " (seed 11), state " << s;
    for (int d = 0; d < space.dimensionCount(); ++d) ASSERT_EQ(space.coordinate(s, d), coords[d]) << "sample " << k << ", dimension " << d;
  }
  EXPECT_GT(above, 900);
  // The last state: every coordinate at its top.
  for (int d = 0; d < space.dimensionCount(); ++d) coords[d] = space.dimension(d).count - 1;
  EXPECT_EQ(space.pack(coords), space.size() - 1);
  // The left arm's abduction (its first dimension, past the right arm's five) moves the
  // state by the product of the five below it.
  const StateIndex start = task.startState();
  StateIndex stride = 1;
  for (int d = 0; d < 5; ++d) stride *= space.dimension(d).count;
  EXPECT_EQ(space.moved(start, 5, 1) - start, stride);
}

// The knob on the character's left (the hinge on its right) with the right arm acting: only
// the other, left, hand can reach it, and its palm alone unlatches the door.
TEST(DoorTaskTwoArms, TheOtherPalmAloneOpensTheDoor) {
  learn::DoorSceneOptions scene;
  scene.hinge_on_left = false;
  DoorTaskOptions o = twoArms(Control::kFk);
  o.arm = Side::kRight;
  const DoorTask task(makeBiped(), o, scene);
  const std::vector<int> script = actionsNamed(task, {"left arm up", "left arm forward", "left arm forward", "walk forward", "walk forward"});
  TaskData data(task);
  StateIndex s = reset(task, data, task.startState());
  std::vector<StepResult> results;
  for (int a : script) {
    results.push_back(step(task, data, s, a));
    s = results.back().next;
  }
  EXPECT_FALSE(results[0].event);
  EXPECT_FALSE(results[1].event);
  EXPECT_TRUE(results[2].event) << "the left palm on the knob";
  EXPECT_EQ(results[4].outcome, Outcome::kGoal);
  std::string why;
  EXPECT_TRUE(validateSolution(task, script, &why)) << why;
  // The right hand stayed hanging all along: its joints are at the start's.
  float upper[3], middle, hand[3], startUpper[3], startMiddle, startHand[3];
  task.armAngles(s, upper, middle, hand);
  task.armAngles(task.startState(), startUpper, startMiddle, startHand);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(upper[k], startUpper[k]);
  // With one arm (the right) the same scene has no left-arm actions, and the right hand
  // reaching across does not get there in five.
  DoorTaskOptions one = o;
  one.both_arms = false;
  const DoorTask single(makeBiped(), one, scene);
  for (int a = 0; a < single.actionCount(); ++a) EXPECT_EQ(single.action(a).name.find("left"), std::string::npos);
  const Solution best = shortestSolution(single);
  EXPECT_TRUE(!best.reaches_goal || best.actions.size() > script.size());
}

TEST(DoorTaskTwoArms, TheActingPalmOpensItAsBefore) {
  const DoorTask task(makeBiped(), twoArms(Control::kFk6));
  const std::vector<int> script = actionsNamed(task, {"right arm up", "right arm forward", "right arm forward", "walk forward", "walk forward"});
  std::string why;
  EXPECT_TRUE(validateSolution(task, script, &why)) << why;
  // The left arm swung forward into the door's panel (no knob on that side) collides, as the
  // right one would.
  const std::vector<int> bad = actionsNamed(task, {"left arm forward", "left arm forward", "left arm forward", "left arm forward", "left arm forward"});
  EXPECT_FALSE(validateSolution(task, bad, &why));
  EXPECT_NE(why.find("(left arm forward) collides"), std::string::npos) << why;
}

TEST(DoorTaskTwoArms, OnlyTheDoorWithFkOrFk6) {
  DoorTaskOptions o = twoArms(Control::kIk);
  try {
    const DoorTask task(makeBiped(), o);
    ADD_FAILURE() << "ik with both arms accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("both_arms"), std::string::npos) << e.what();
  }
  o = twoArms(Control::kFk);
  o.kind = TaskKind::kGrab;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

// The breadth-first search over 10^12 (state, door) pairs stops at its budget: unknown, not
// none; with the default budget it finds the one-arm optimum (the other arm can hang).
TEST(DoorTaskTwoArms, TheBreadthFirstSearchIsBounded) {
  const DoorTask task(makeBiped(), twoArms(Control::kFk6));
  const ShortestSearch small = searchShortest(task, 64, 50);
  EXPECT_EQ(small.result, SearchResult::kUnknown);
  EXPECT_EQ(small.nodes, 50u);
  EXPECT_FALSE(small.solution.reaches_goal);
  const ShortestSearch full = searchShortest(task);
  ASSERT_EQ(full.result, SearchResult::kFound);
  EXPECT_EQ(full.solution.actions.size(), shortestSolution(DoorTask(makeBiped(), oneArm(Control::kFk6))).actions.size());
  std::vector<int> actions = full.solution.actions;
  std::string why;
  EXPECT_TRUE(validateSolution(task, actions, &why)) << why;
  // A depth limit below the optimum: none, within the budget.
  EXPECT_EQ(searchShortest(task, 2).result, SearchResult::kNone);
}

// Learning solves both arms with fixed seeds: fk (22 million states, 14 actions) in the
// default epochs, fk6 (4.5 x 10^11 states, 22 actions) in more; sparse tables and memos hold
// only what was visited, and the solutions survive re-simulation from scratch.
TEST(DoorTaskTwoArms, LearningSolvesFkAndFk6) {
  for (const auto& [control, seed, epochs] : {std::tuple{Control::kFk, 1, 20000}, {Control::kFk6, 2, 200000}}) {
    const DoorTask task(makeBiped(), twoArms(control));
    TrainingOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.max_epochs = epochs;
    const TrainingResult r = train(task, o);
    ASSERT_TRUE(r.solved) << controlName(control) << " seed " << seed;
    EXPECT_TRUE(r.q_sparse);
    EXPECT_LT(r.q_rows, 1'000'000u);
    EXPECT_EQ(r.memo_sparse, control == Control::kFk6);
    std::string why;
    EXPECT_TRUE(validateSolution(task, r.solution.actions, &why)) << controlName(control) << ": " << why;
    EXPECT_GE(r.solution_length, static_cast<int>(searchShortest(task).solution.actions.size()));
  }
}

}  // namespace
}  // namespace kine::learn
