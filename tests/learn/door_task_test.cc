// The door task: state counts, scripted sequences, illegal moves, and the memo against a
// fresh evaluation.
#include "learn/door_task.h"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/rig/biped_names.h"
#include "learn/perform.h"
#include "learn/trainer.h"

namespace kine::learn {
namespace {

DoorTask makeTask(Control control, DoorModel door = DoorModel::kExternal) {
  DoorTaskOptions o;
  o.control = control;
  o.door = door;
  return DoorTask(makeBiped(), o);
}

int actionNamed(const DoorTask& task, const std::string& name) {
  for (int a = 0; a < task.actionCount(); ++a) {
    if (task.action(a).name == name) return a;
  }
  ADD_FAILURE() << "no action " << name;
  return 0;
}

TEST(DoorTask, StateAndActionCountsAreThePapers) {
  const DoorTask fk = makeTask(Control::kFk), ik = makeTask(Control::kIk), fk6 = makeTask(Control::kFk6);
  EXPECT_GE(fk.stateCount(), 10000);
  EXPECT_LE(fk.stateCount(), 14000);
  EXPECT_GE(ik.stateCount(), 30000);
  EXPECT_LE(ik.stateCount(), 50000);
  EXPECT_GE(fk6.stateCount(), 2000000);
  EXPECT_EQ(fk.actionCount(), 8);
  EXPECT_EQ(ik.actionCount(), 8);
  EXPECT_EQ(fk6.actionCount(), 12);
  // The door bit doubles the states in the Markov model.
  EXPECT_EQ(makeTask(Control::kFk, DoorModel::kMarkov).stateCount(), 2 * fk.stateCount());
  // The forearm dimension: 0..140 degrees in 20 degree steps, forbidden -20 and 160.
  const Dimension& forearm = fk.space().dimension(2);
  EXPECT_EQ(forearm.name, "forearm");
  EXPECT_DOUBLE_EQ(forearm.value(0), -20.0);
  EXPECT_DOUBLE_EQ(forearm.value(forearm.count - 1), 160.0);
}

TEST(DoorTask, ScriptedSequenceOpensTheDoorAndPasses) {
  for (const DoorModel model : {DoorModel::kExternal, DoorModel::kMarkov}) {
    const DoorTask task = makeTask(Control::kFk, model);
    TaskData data(task);
    StateIndex s = reset(task, data, task.startState());
    const char* script[] = {"arm up", "arm forward", "arm forward", "walk forward", "walk forward"};
    std::vector<StepResult> results;
    for (const char* name : script) {
      results.push_back(step(task, data, s, actionNamed(task, name)));
      s = results.back().next;
    }
    for (int k = 0; k < 2; ++k) {
      EXPECT_FALSE(results[k].terminal) << k;
      EXPECT_FALSE(results[k].event) << k;
      EXPECT_EQ(results[k].reward, 0.0f);
    }
    EXPECT_TRUE(results[2].event);  // the palm reaches the knob
    EXPECT_FALSE(results[2].terminal);
    EXPECT_TRUE(data.event);
    EXPECT_FALSE(results[3].terminal);    // in the doorway
    EXPECT_TRUE(results[4].terminal);
    EXPECT_EQ(results[4].outcome, Outcome::kGoal);
    EXPECT_EQ(results[4].reward, task.options().goal_reward);
    std::vector<int> actions;
    for (const char* name : script) actions.push_back(actionNamed(task, name));
    std::string why;
    EXPECT_TRUE(validateSolution(task, actions, &why)) << why;
  }
}

TEST(DoorTask, CollisionsAndForbiddenStatesEndEpochsNegatively) {
  const DoorTask task = makeTask(Control::kFk);
  TaskData data(task);
  const float illegal = task.options().illegal_reward;
  // Into the closed door.
  StateIndex s = reset(task, data, task.startState());
  StepResult r = step(task, data, s, actionNamed(task, "walk forward"));
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kCollision);
  EXPECT_EQ(r.reward, illegal);
  // The arm hangs at its lower limit: one more step down is a forbidden state.
  s = reset(task, data, task.startState());
  r = step(task, data, s, actionNamed(task, "arm down"));
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kForbidden);
  EXPECT_EQ(r.reward, illegal);
  EXPECT_TRUE(task.space().forbidden(r.next));
  // Off the back of the route.
  s = task.startState();
  for (int k = 0; k < 10 && !r.terminal; ++k) {
    r = step(task, data, s, actionNamed(task, "walk backward"));
    s = r.next;
  }
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.reward, illegal);
  std::string why;
  EXPECT_FALSE(validateSolution(task, {actionNamed(task, "walk forward")}, &why));
  EXPECT_NE(why.find("collides"), std::string::npos) << why;
}

TEST(DoorTask, MemoMatchesAFreshEvaluation) {
  const DoorTask task = makeTask(Control::kIk);
  TaskData data(task), fresh(task);
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> any(0, task.stateCount() - 1), action(0, task.actionCount() - 1);
  int touches = 0;
  for (int k = 0; k < 20000; ++k) {
    StateIndex s = reset(task, data, any(rng));
    const int a = action(rng);
    const StepResult r = step(task, data, s, a);
    if (r.outcome == Outcome::kForbidden && r.next == s) continue;  // off the grid: no state
    Outcome expected = evaluateState(task, fresh, r.next, data.event);
    if (expected != Outcome::kForbidden && expected != Outcome::kCollision &&
        task.evaluateMove(fresh, s, a, false) == Outcome::kCollision) {
      ASSERT_EQ(r.outcome, Outcome::kCollision) << "sample " << k << ": the move sweeps through the scene";
      continue;
    }
    if (r.event) {
      ++touches;
      expected = evaluateState(task, fresh, r.next, true);
    }
    ASSERT_EQ(r.outcome, expected) << "sample " << k;
  }
  (void)touches;
}

TEST(DoorTask, AThinBodyCannotWalkThroughTheClosedDoor) {
  // A small character is thinner than a walking step is long: without the sweep between two
  // walk positions it would pass the closed door without touching it.
  BipedOptions small;
  small.height = 1.2f;
  const DoorTask task(makeBiped(small), DoorTaskOptions{});
  TaskData data(task);
  StateIndex s = reset(task, data, task.startState());
  StepResult r = step(task, data, s, actionNamed(task, "walk forward"));
  ASSERT_FALSE(r.terminal);
  r = step(task, data, r.next, actionNamed(task, "walk forward"));
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kCollision);
  const Solution best = shortestSolution(task);
  ASSERT_TRUE(best.reaches_goal);
  EXPECT_TRUE(std::find(best.event.begin(), best.event.end(), 1) != best.event.end());
}

TEST(DoorTask, ShortestSolutionsAreAsInThePaper) {
  const Solution fk = shortestSolution(makeTask(Control::kFk));
  ASSERT_TRUE(fk.reaches_goal);
  EXPECT_GE(fk.actions.size(), 4u);
  EXPECT_LE(fk.actions.size(), 6u);
  const Solution ik = shortestSolution(makeTask(Control::kIk));
  ASSERT_TRUE(ik.reaches_goal);
  EXPECT_GE(ik.actions.size(), 6u);
  EXPECT_LE(ik.actions.size(), 8u);
}

TEST(DoorTask, IkGridPlacesThePalmOnReachablePoints) {
  const DoorTask task = makeTask(Control::kIk);
  TaskData data(task);
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int> any(0, task.stateCount() - 1);
  int reachable = 0;
  for (int k = 0; k < 2000; ++k) {
    const int s = any(rng);
    if (!task.poseFor(s, data.pose)) continue;
    ++reachable;
    const glm::vec3 wrist = data.pose.world[task.arm().end].translation;
    ASSERT_LT(glm::distance(wrist, task.palmTarget(s)), 1e-4f) << "state " << s;
  }
  EXPECT_GT(reachable, 400);
}

TEST(DoorTask, BadOptionsAreRejected) {
  DoorTaskOptions o;
  o.step_degrees = 0;
  EXPECT_THROW(DoorTask(makeBiped(), o), std::invalid_argument);
  o = {};
  o.walk_positions = 3;
  EXPECT_THROW(DoorTask(makeBiped(), o), std::invalid_argument);
  EXPECT_THROW(parseControl("fk7"), std::invalid_argument);
  o = {};
  o.root_name = "Bip001";
  EXPECT_THROW(DoorTask(makeBiped(), o), std::invalid_argument);
}

TEST(DoorTaskOptions, PerControlDefaultsAreResolvedInOnePlace) {
  DoorTaskOptions o;
  for (const auto& [control, positions] : {std::pair{Control::kFk, 6}, {Control::kIk, 8}, {Control::kFk6, 10}}) {
    o.control = control;
    EXPECT_EQ(resolved(o).walk_positions, positions);
    // The task's state space has that many walking positions, and reports the resolved value.
    if (control != Control::kFk6) {
      const DoorTask task(makeBiped(), o);
      EXPECT_EQ(task.options().walk_positions, positions);
      EXPECT_EQ(task.space().dimension(task.walkDimension()).count, positions);
    }
  }
  o.walk_positions = 7;
  EXPECT_EQ(resolved(o).walk_positions, 7);
  o.walk_positions = 4;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

// A goal region beyond the wall: the route grows to reach it and the goal is the first
// position whose root stands in it; one off the way or before the wall is refused.
TEST(DoorTask, AGoalRegionIsWhereTheWalkEnds) {
  learn::DoorSceneOptions scene;
  scene.goal = Obb{{0.0f, 0.0f, 1.9f}, glm::mat3(1.0f), {0.5f, 0.05f, 0.3f}};
  const DoorTask task(makeBiped(), DoorTaskOptions{}, scene);
  const StateSpace& space = task.space();
  const int walk = task.walkDimension();
  for (int i = 0; i < space.dimension(walk).count; ++i) {
    const float z = static_cast<float>(space.dimension(walk).value(i));  // the root's z: it starts at 0
    const bool inside = z >= 1.6f - 1e-4f && z <= 2.2f + 1e-4f;
    if (i < task.goalWalkIndex()) {
      EXPECT_FALSE(inside) << i;
    }
    if (i == task.goalWalkIndex()) {
      EXPECT_TRUE(inside) << i << " at " << z;
    }
  }
  const Solution best = shortestSolution(task);
  ASSERT_TRUE(best.reaches_goal);
  const glm::vec3 end = task.rootPosition(best.states.back());
  EXPECT_GE(end.z, 1.6f - 1e-4f);
  EXPECT_LE(end.z, 2.2f + 1e-4f);
  learn::DoorSceneOptions off = scene;
  off.goal->center.x = 2.0f;  // beside the way
  EXPECT_THROW(DoorTask(makeBiped(), DoorTaskOptions{}, off), std::invalid_argument);
  learn::DoorSceneOptions before = scene;
  before.goal->center.z = 0.2f;  // this side of the wall
  EXPECT_THROW(DoorTask(makeBiped(), DoorTaskOptions{}, before), std::invalid_argument);
}

}  // namespace
}  // namespace kine::learn

namespace kine::learn {
namespace {

// The slow oracle: the frames of a move at 600 evenly spaced times, each checked exactly, as
// the bake plays them (learn/perform.h). Returns whether every one is clear.
bool everyFrameClear(const Task& task, TaskData& data, StateIndex from, int action, bool event) {
  const TaskAction& a = task.action(action);
  const StateIndex to = task.space().moved(from, a.dimension, a.delta);
  TaskData fresh(task);
  const bool touchEnd = !event && evaluateState(task, fresh, to, false) == Outcome::kTouch;
  const Skeleton& s = task.skeleton();
  const TwoBoneChain legs[2] = {legChain(s, Side::kLeft), legChain(s, Side::kRight)};
  for (int k = 0; k <= 600; ++k) {
    const float t = static_cast<float>(k) / 600.0f;
    if (a.dimension == task.walkDimension()) {
      task.poseFor(from, data.pose);
      const glm::vec3 feet[2] = {data.pose.world[legs[0].end].translation, data.pose.world[legs[1].end].translation};
      const glm::vec3 r0 = task.rootPosition(from);
      const StepFrame f = stepFrame(r0, task.rootPosition(to).z - r0.z, feet, task.leadFoot(r0), t, kStepPelvisDropM, kStepHeightM);
      data.pose.local_translations[0] = f.root;
      forwardKinematics(s, data.pose);
      placeFeet(s, data.pose, legs, f.feet);
    } else {
      task.poseBetween(from, to, t, data.pose);
    }
    if (!task.frameClear(data, 0.0f, event, touchEnd)) return false;
  }
  return true;
}

// Every move the learner calls clear is clear at every frame the oracle samples (on the bodies
// and controls whose solutions used to collide once baked), and the check is not so cautious
// that it refuses many clear moves.
TEST(DoorTask, AMoveCalledClearIsClearAtEveryFrame) {
  int collidingMoves = 0;
  for (const auto& [height, control] : {std::pair{1.40f, Control::kFk}, std::pair{1.85f, Control::kFk}, std::pair{1.70f, Control::kIk}}) {
    BipedOptions body;
    body.height = height;
    DoorTaskOptions o;
    o.control = control;
    const DoorTask task(makeBiped(body), o);
    TaskData data(task), oracle(task), walker(task);
    std::mt19937_64 rng(11);
    int clear = 0, refused = 0, colliding = 0;
    // Random walks from the start (where learning explores, in front of the door), restarted
    // when a move is illegal; every move tried is compared.
    StateIndex s = reset(task, walker, task.startState());
    for (int k = 0; k < 700; ++k) {
      const int a = static_cast<int>(rng() % static_cast<unsigned>(task.actionCount()));
      const StateIndex from = s;
      const bool before = walker.event;
      const StepResult r = step(task, walker, s, a);
      s = r.terminal ? reset(task, walker, task.startState()) : r.next;
      if (before) continue;  // the oracle checks moves before the door opens
      const StateIndex at = from;
      const TaskAction& act = task.action(a);
      const int c = task.space().coordinate(at, act.dimension) + act.delta;
      if (c < 0 || c >= task.space().dimension(act.dimension).count) continue;
      const StateIndex to = task.space().moved(at, act.dimension, act.delta);
      const Outcome end = evaluateState(task, data, to, false);
      if (end == Outcome::kForbidden || end == Outcome::kCollision) continue;
      const bool checked = task.evaluateMove(data, at, a, false) == Outcome::kFree;
      const bool truth = everyFrameClear(task, oracle, at, a, false);
      ASSERT_TRUE(!checked || truth) << height << " m " << controlName(control) << ": '" << act.name << "' from state " << at
                                     << " is called clear but a frame collides";
      (truth ? clear : colliding)++;
      refused += truth && !checked;
    }
    EXPECT_GT(clear, 50) << height;
    EXPECT_LE(refused, clear / 10) << height << " m " << controlName(control) << ": " << refused << " of " << clear << " clear moves refused";
    std::printf("%.2f m %s: %d clear moves (%d refused), %d colliding\n", height, controlName(control), clear, refused, colliding);
    collidingMoves += colliding;
  }
  EXPECT_GE(collidingMoves, 5) << "the walks should meet the scene on the way now and then, or the oracle is not tested";
}

// The door swinging open past the body after the touch: every angle from closed to open.
TEST(DoorTask, TheDoorsSwingCalledClearIsClearAtEveryAngle) {
  const DoorTask task = makeTask(Control::kIk);
  TaskData data(task);
  std::mt19937_64 rng(12);
  int touches = 0;
  for (int k = 0; k < 20000 && touches < 40; ++k) {
    const StateIndex s = static_cast<StateIndex>(rng() % static_cast<std::uint64_t>(task.stateCount()));
    if (evaluateState(task, data, s, false) != Outcome::kTouch) continue;
    ++touches;
    const bool checked = task.evaluateEventPlay(data, s) == Outcome::kFree;
    bool truth = true;
    task.poseFor(s, data.pose);
    CollisionState cs(task.world());
    cs.body_body = false;
    updateBodyBoxes(task.world(), data.pose, cs);
    for (int a = 0; a <= 900 && truth; ++a) {
      cs.hinge_angles[0] = task.doorOpenRadians() * static_cast<float>(a) / 900.0f;
      updateSceneBoxes(task.world(), cs);
      truth = !queryContacts(task.world(), cs, task.contactRules(DoorPhase::kSwinging)).collision;
    }
    ASSERT_TRUE(!checked || truth) << "state " << s << ": the swing is called clear but an angle collides";
  }
  EXPECT_GT(touches, 5);
}

}  // namespace
}  // namespace kine::learn
