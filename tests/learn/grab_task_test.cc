// The grab task: the cup is taken only where the hand can close on it, goes with the hand,
// and the goal is the cup raised by the lift height; it solves with a fixed seed.
#include "learn/grab_task.h"


#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "learn/bake.h"
#include "learn/trainer.h"

namespace kine::learn {
namespace {

learn::DoorSceneOptions grabScene() {
  learn::DoorSceneOptions s;
  s.wall_distance = 2.0f;
  auto box = [](const char* name, glm::vec3 size, glm::vec3 at) {
    learn::SceneBox b;
    b.name = name;
    b.box.center = at;
    b.box.half_extents = 0.5f * size;
    return b;
  };
  s.obstacles.push_back(box("table", {1.0f, 0.9f, 0.5f}, {-0.2f, 0.45f, 0.87f}));
  s.obstacles.push_back(box("cup", {0.08f, 0.1f, 0.08f}, {-0.22f, 0.95f, 0.70f}));
  return s;
}

TaskOptions grabOptions(Control control) {
  TaskOptions o;
  o.kind = TaskKind::kGrab;
  o.control = control;
  return o;
}

TEST(GrabTask, SolvesWithAFixedSeedAndTheSolutionSurvivesResimulation) {
  const GrabTask task(makeBiped(), grabOptions(Control::kIk), grabScene());
  TrainingOptions o;
  o.seed = 1;
  const TrainingResult r = train(task, o);
  ASSERT_TRUE(r.solved);
  std::string why;
  EXPECT_TRUE(validateSolution(task, r.solution.actions, &why)) << why;
  const Solution best = shortestSolution(task);
  ASSERT_TRUE(best.reaches_goal);
  EXPECT_GE(r.solution_length, static_cast<int>(best.actions.size()));
  // The hand closes on the cup exactly once, and the goal comes after it.
  int grasps = 0;
  for (int a : r.solution.actions) grasps += task.action(a).dimension == task.eventDimension();
  EXPECT_EQ(grasps, 1);
  EXPECT_TRUE(r.solution.event.back());
}

TEST(GrabTask, ClosingTheHandAwayFromTheCupIsIllegal) {
  const GrabTask task(makeBiped(), grabOptions(Control::kIk), grabScene());
  TaskData data(task);
  int grasp = -1;
  for (int a = 0; a < task.actionCount(); ++a) {
    if (task.action(a).dimension == task.eventDimension()) grasp = a;
  }
  ASSERT_GE(grasp, 0);
  EXPECT_EQ(task.action(grasp).name, "grasp");
  const StateIndex s = reset(task, data, task.startState());
  const StepResult r = step(task, data, s, grasp);  // the cup is 0.7 m ahead
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.outcome, Outcome::kForbidden);
  EXPECT_FALSE(data.event);
}

TEST(GrabTask, TheHeldCupGoesWithTheHandAndTheGoalIsTheLift) {
  const GrabTask task(makeBiped(), grabOptions(Control::kIk), grabScene());
  TaskData data(task);
  const Solution best = shortestSolution(task);
  ASSERT_TRUE(best.reaches_goal);
  const glm::vec3 rest = task.objectRest();
  float gripAtGrasp = 0.0f, gripAtEnd = 0.0f;
  for (std::size_t k = 0; k < best.states.size(); ++k) {
    const StateIndex s = best.states[k];
    Pose p(task.skeleton());
    ASSERT_TRUE(task.poseFor(s, p));
    CollisionState cs(task.world());
    updateBodyBoxes(task.world(), p, cs);
    const bool held = best.event[k] != 0;
    const GrabTask::Contacts c = task.contacts(cs, held ? GrabPhase::kHolding : GrabPhase::kReaching);
    EXPECT_FALSE(c.collision) << k << ": " << task.describe(c);
    const Obb cup = cs.scene[task.object()];
    if (!held) {
      EXPECT_EQ(cup.center, rest) << k;
      continue;
    }
    // Held: the cup's centre is the grip (the middle of the palm), or over the table no lower
    // than it stood; lifted by how far it rose.
    const glm::vec3 grip = task.grip(cs);
    if (best.event[k - 1] == 0) gripAtGrasp = grip.y;
    gripAtEnd = grip.y;
    EXPECT_NEAR(cup.center.x, grip.x, 1e-5f);
    EXPECT_NEAR(cup.center.z, grip.z, 1e-5f);
    EXPECT_NEAR(cup.center.y, std::max(grip.y, rest.y), 1e-5f);
    EXPECT_NEAR(c.lifted, cup.center.y - rest.y, 1e-5f);
    const bool last = k + 1 == best.states.size();
    EXPECT_EQ(c.lifted >= task.options().lift_m - 1e-4f, last) << k << ": lifted " << c.lifted;
  }
  // The arm lifts it, not the closing hand alone: the grip rises after the grasp by at least
  // the lift less what closing may raise it (half the cup's height, 5 cm, and the margin).
  EXPECT_GE(gripAtEnd - gripAtGrasp, task.options().lift_m - (0.05f + task.options().grasp_margin_m) - 1e-4f);
}

TEST(GrabTask, ALiftTheClosingHandAloneCouldReachIsRefused) {
  TaskOptions o = grabOptions(Control::kIk);
  o.lift_m = 0.08f;  // closing the hand may raise the 10 cm cup by 5 cm + the 5 cm margin
  try {
    const GrabTask task(makeBiped(), o, grabScene());
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--lift: expected more than 0.11 m"), std::string::npos) << e.what();
  }
  learn::DoorSceneOptions withGoal = grabScene();
  withGoal.goal = Obb{{0, 0, 2}, glm::mat3(1.0f), {1, 1, 1}};
  EXPECT_THROW(GrabTask(makeBiped(), grabOptions(Control::kIk), withGoal), std::invalid_argument);
  o = grabOptions(Control::kIk);
  o.object = "";
  EXPECT_THROW(GrabTask(makeBiped(), o, grabScene()), std::invalid_argument);
}

TEST(GrabTask, ASceneWithoutTheObjectOrWithOneTooBigToHoldIsRefused) {
  learn::DoorSceneOptions empty;
  try {
    const GrabTask task(makeBiped(), grabOptions(Control::kIk), empty);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected an obstacle named 'cup'"), std::string::npos) << e.what();
  }
  learn::DoorSceneOptions big = grabScene();
  big.obstacles[1].box.half_extents = glm::vec3(0.3f);
  EXPECT_THROW(GrabTask(makeBiped(), grabOptions(Control::kIk), big), std::invalid_argument);
  TaskOptions other = grabOptions(Control::kIk);
  other.object = "table";  // 1 m across
  EXPECT_THROW(GrabTask(makeBiped(), other, grabScene()), std::invalid_argument);
  other.object = "knob";  // the door's own
  EXPECT_THROW(GrabTask(makeBiped(), other, grabScene()), std::invalid_argument);
}

TEST(GrabTask, TheBakeClosesTheHandAndCarriesTheCupWithoutACollision) {
  const GrabTask task(makeBiped(), grabOptions(Control::kIk), grabScene());
  const Solution best = shortestSolution(task);
  ASSERT_TRUE(best.reaches_goal);
  BakeReport report;
  const MotionClip clip = bakeSolution(task, best, {}, &report);
  EXPECT_EQ(report.first_collision_frame, -1) << report.first_collision;
  ASSERT_GT(report.touch_frame, 0);
  ASSERT_EQ(clip.moverCount(), 1);
  // Before the hand closes the cup stands still; after, it keeps its place in the palm: at the
  // grip, frame after frame (the palm's middle over the table, never lower than it stood).
  Pose pose(task.skeleton());
  CollisionState cs(task.world());
  for (int f = 0; f < clip.frameCount(); ++f) {
    poseAtFrame(task.skeleton(), clip, f, pose);
    updateBodyBoxes(task.world(), pose, cs);
    const glm::vec3 offset = clip.mover(f, 0);
    if (f + 12 < report.touch_frame) {
      EXPECT_EQ(offset, glm::vec3(0.0f)) << f;
    } else if (f >= report.touch_frame) {
      const glm::vec3 expected = task.carriedOffset(cs);
      EXPECT_LT(glm::distance(offset, expected), 1e-5f) << f;
    }
  }
  EXPECT_GE(clip.mover(clip.frameCount() - 1, 0).y, task.options().lift_m - 1e-4f);
}

}  // namespace
}  // namespace kine::learn

namespace kine::learn {
namespace {

// The hand closing on the cup is checked as the bake plays it: the fingers curl into their
// closed pose and the cup slides into the palm. A grasp whose closing fingers would meet the cup
// (or a box of the scene) is illegal, so what the search finds bakes clean at 30 and 120 fps,
// and every held state has the fingers closed as the bake holds them (before, fk6's learned
// grasp put a finger through the cup).
TEST(GrabTask, TheClosingHandIsCheckedAsTheBakePlaysIt) {
  for (Control c : {Control::kIk, Control::kFk6}) {
    const GrabTask task(makeBiped(), grabOptions(c), grabScene());
    const Solution best = shortestSolution(task);
    ASSERT_TRUE(best.reaches_goal) << controlName(c);
    TaskData data(task);
    int grasp = -1;
    for (std::size_t k = 0; k < best.actions.size(); ++k) {
      if (task.action(best.actions[k]).dimension == task.eventDimension()) grasp = static_cast<int>(k);
    }
    ASSERT_GE(grasp, 0);
    EXPECT_EQ(task.evaluateEventPlay(data, best.states[grasp]), Outcome::kFree);
    for (float fps : {30.0f, 120.0f}) {
      BakeOptions o;
      o.fps = fps;
      BakeReport report;
      bakeSolution(task, best, o, &report);
      EXPECT_EQ(report.first_collision_frame, -1) << controlName(c) << " at " << fps << " fps: " << report.first_collision;
    }
  }
  // The fingers the check curls are the hand's.
  const GrabTask task(makeBiped(), grabOptions(Control::kIk), grabScene());
  Pose pose(task.skeleton());
  task.poseFor(task.startState(), pose);
  int curled = 0;
  for (int j = 0; j < task.skeleton().jointCount(); ++j) {
    const glm::quat before = pose.local_rotations[j];
    Pose closed = pose;
    task.curlFingers(closed, 1.0f);
    curled += closed.local_rotations[j] != before;
  }
  EXPECT_GE(curled, 1) << "the hand has fingers that curl";
}

// The held cup goes with the hand on every move, and the check of a move's frames grows it by
// how far it can move (GrabTask::carriedSpeed, from the hand box's bound) as it grows the body
// boxes. Measured on random held moves at 600 evenly spaced frames, each placed exactly: the
// cup never moves faster than that bound, which is not loose by orders of magnitude either.
// (A cup that dropped into the hand once the grip passed the table's edge, as it did before
// it came down that edge at 45 degrees, jumped 3.3 cm in a 1/600 step under fk6 and failed.)
TEST(GrabTask, TheHeldCupMovesNoFasterThanTheBoundItIsGrownBy) {
  for (Control c : {Control::kIk, Control::kFk6}) {
    const GrabTask task(makeBiped(), grabOptions(c), grabScene());
    TaskData data(task);
    std::vector<float> speeds(task.world().bodyBoxes().size());
    std::mt19937_64 rng(5);
    int moves = 0;
    float tightest = 0.0f;  // the largest measured speed over its bound
    for (int k = 0; k < 400000 && moves < 300; ++k) {
      const StateIndex from = static_cast<StateIndex>(rng() % static_cast<std::uint64_t>(task.stateCount()));
      if (task.space().coordinate(from, task.eventDimension()) != 1) continue;
      const int a = static_cast<int>(rng() % static_cast<unsigned>(task.actionCount()));
      const TaskAction& act = task.action(a);
      if (act.dimension == task.eventDimension() || act.dimension == task.walkDimension()) continue;
      const int toCoordinate = task.space().coordinate(from, act.dimension) + act.delta;
      if (toCoordinate < 0 || toCoordinate >= task.space().dimension(act.dimension).count) continue;
      const StateIndex to = task.space().moved(from, act.dimension, act.delta);
      if (evaluateState(task, data, from, true) != Outcome::kFree || evaluateState(task, data, to, true) == Outcome::kForbidden) continue;
      ++moves;
      task.moveSpeeds(from, to, speeds);
      const float bound = task.carriedSpeed(speeds);
      glm::vec3 last(0.0f);
      for (int f = 0; f <= 600; ++f) {
        task.poseBetween(from, to, static_cast<float>(f) / 600.0f, data.pose);
        task.frameClear(data, 0.0f, true, false);  // places the held cup
        const glm::vec3 at = data.after.mover_offsets[0];
        if (f > 0) {
          const float speed = glm::distance(at, last) * 600.0f;
          ASSERT_LE(speed, bound * 1.001f + 1e-4f) << controlName(c) << ": '" << act.name << "' from held state " << from << ", frame " << f << " from " << last.x << " " << last.y << " " << last.z << " to " << at.x << " " << at.y << " " << at.z;
          if (bound > 0.0f) tightest = std::max(tightest, speed / bound);
        }
        last = at;
      }
    }
    std::printf("%s: %d held moves, the cup's fastest at %.2f of its bound\n", controlName(c), moves, tightest);
    EXPECT_EQ(moves, 300) << controlName(c);
    EXPECT_GT(tightest, 0.2f) << controlName(c) << ": the bound is loose";
  }
}

}  // namespace
}  // namespace kine::learn
