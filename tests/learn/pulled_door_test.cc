// A door that swings toward the character is pulled open: the touch takes hold of the knob,
// the door follows the hand as the character steps back, and once the rest of its swing is
// clear of the body the hand lets go and it swings open. Checked against the geometry (the
// hinge turning toward the character, the knob at the hand), the breadth-first search (the
// way through steps back first) and the bake (the hand stays on the knob while it holds it).
#include <cmath>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "kine/biped.h"
#include "learn/bake.h"
#include "learn/body_grid.h"
#include "learn/door_task.h"
#include "learn/recorded.h"
#include "learn/trainer.h"

namespace kine::learn {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// The paper's room with the door swinging toward the character and its knob at 1.1 m (the
// 1.75 m Biped cannot hold a 1.0 m knob two steps back: see PulledDoor.ALowKnobOutOfReachTwoStepsBackIsUnsolvable).
learn::DoorSceneOptions pulledScene(float knobHeight = 1.1f) {
  learn::DoorSceneOptions s;
  s.swing_toward = true;
  s.knob_height = knobHeight;
  return s;
}

DoorTaskOptions withControl(Control c) {
  DoorTaskOptions o;
  o.control = c;
  return o;
}

TEST(PulledDoor, ThePanelSitsInTheNearFaceAndTurnsTowardTheCharacter) {
  const learn::DoorSceneOptions o = pulledScene();
  const Scene scene = learn::makeDoorScene(o);
  const Obb door = scene.objects[scene.findObject("door")].box;
  EXPECT_NEAR(door.center.z - door.half_extents.z, o.wall_distance, 1e-5f);
  EXPECT_NEAR(door.center.z + door.half_extents.z, o.wall_distance + o.door_thickness, 1e-5f);
  // At 90 degrees the knob has turned about the hinge (x = +w/2, z = the near face) to the
  // character's side: from (x, z) relative to the hinge to (-z, x) for a hinge on the left.
  const int knob = scene.findObject("knob");
  const glm::vec3 closed = scene.objects[knob].box.center;
  const glm::vec3 pivot(0.5f * o.door_width, 0.0f, o.wall_distance);
  const float angles[1] = {0.5f * kPi};
  const glm::vec3 open = worldBox(scene, knob, std::span<const float>(angles, 1)).center;
  const glm::vec3 rel = closed - pivot;
  EXPECT_NEAR(open.x, pivot.x - rel.z, 1e-4f);
  EXPECT_NEAR(open.z, pivot.z + rel.x, 1e-4f);
  EXPECT_LT(open.z, o.wall_distance - 0.8f);  // toward the character
  EXPECT_NEAR(open.y, closed.y, 1e-5f);
  // The right-hinged door turns the other way about its own hinge, also toward the character.
  learn::DoorSceneOptions right = o;
  right.hinge_on_left = false;
  const Scene r = learn::makeDoorScene(right);
  EXPECT_LT(worldBox(r, r.findObject("knob"), std::span<const float>(angles, 1)).center.z, o.wall_distance - 0.8f);
}

// No held state beyond the door's plane: a step between two held states cannot slip the body
// through the door (the walking step between them is not swept).
TEST(PulledDoor, NoHeldStateLiesBeyondTheDoorsPlane) {
  DoorTaskOptions o = withControl(Control::kFk);
  o.walk_step_m = 0.6f;  // long steps: positions past the wall
  const DoorTask task(makeBiped(), o, pulledScene());
  TaskData data(task);
  const float plane = task.world().scene().hinges[0].pivot.z;
  int beyond = 0;
  for (StateIndex s = 0; s < task.stateCount(); ++s) {
    if (task.doorLevel(s) != 1 || task.rootPosition(s).z < plane) continue;
    ++beyond;
    EXPECT_EQ(task.evaluate(data, s, true), Outcome::kForbidden) << s;
  }
  EXPECT_GT(beyond, 0);
}

TEST(PulledDoor, TheDoorsStateIsClosedHeldOpenInTheState) {
  const DoorTask task(makeBiped(), withControl(Control::kFk), pulledScene());
  ASSERT_TRUE(task.pulled());
  EXPECT_EQ(task.options().door, DoorModel::kMarkov);
  ASSERT_GE(task.doorDimension(), 0);
  EXPECT_EQ(task.space().dimension(task.doorDimension()).count, 3);
  EXPECT_EQ(task.stateCount(), 11520 * 3);
  EXPECT_EQ(task.actionCount(), 8);  // no door action: the touch takes hold, the body's clearance lets go
}

// Holding, the door stands at the wrist's angle about the hinge, from where the wrist holds
// the closed door's knob; the wrist is then put on the knob there, and reading the angle back
// from that pose gives the same angle.
TEST(PulledDoor, HeldTheDoorFollowsTheHandAndTheWristIsOnTheKnob) {
  const DoorTask task(makeBiped(), withControl(Control::kIk), pulledScene());
  const SceneHinge& hinge = task.world().scene().hinges[0];
  TaskData data(task);
  int checked = 0, roundTrips = 0;
  for (StateIndex s = 0; s < task.stateCount() && checked < 50; s += 97) {
    if (task.doorLevel(s) != 1 || !task.poseFor(s, data.pose)) continue;
    const glm::vec3 wrist = data.pose.world[task.arm().end].translation;
    // The angle in the floor's plane, here from atan2 of x and z: a turn about -Y (the hinge on
    // the left) from the held point of the closed door to the wrist.
    const glm::vec3 k = task.knobPosition() + task.grip() - hinge.pivot, h = wrist - hinge.pivot;
    const float sign = hinge.axis.y < 0.0f ? -1.0f : 1.0f;
    float want = sign * (std::atan2(-h.z, h.x) - std::atan2(-k.z, k.x));
    want = std::clamp(want, 0.0f, task.doorOpenRadians());
    float angle = -1.0f;
    const bool reached = task.holdDoor(data.pose, angle);
    EXPECT_NEAR(angle, want, 1e-4f) << s;
    if (!reached) continue;
    ++checked;
    const glm::vec3 target = hinge.pivot + glm::angleAxis(angle, hinge.axis) * k;
    const glm::vec3 held = data.pose.world[task.arm().end].translation;
    const float a[1] = {angle};
    const glm::vec3 knob = worldBox(task.world().scene(), task.knob(), std::span<const float>(a, 1)).center;
    EXPECT_LT(glm::distance(held, knob), glm::length(task.grip()) + task.options().grasp_margin_m + 1e-3f) << s;
    if (glm::distance(held, target) > 1e-3f) continue;  // at the reach's limit the wrist stops short
    EXPECT_NEAR(task.heldAngle(data.pose), angle, 2e-3f) << s;
    ++roundTrips;
  }
  EXPECT_GT(checked, 10);
  EXPECT_GT(roundTrips, 5);
}

// The way through: take hold, step back (pulling), let go once clear, then walk through.
void expectSteppedBackFirst(const DoorTask& task, const Solution& sol) {
  ASSERT_TRUE(sol.reaches_goal);
  const int walk = task.walkDimension();
  const int start = task.space().coordinate(task.startState(), walk);
  int touched = -1, released = -1, backWhileHeld = 0;
  for (std::size_t k = 0; k + 1 < sol.states.size(); ++k) {
    const int was = task.doorLevel(sol.states[k]), is = task.doorLevel(sol.states[k + 1]);
    EXPECT_GE(is, was) << "the door's state goes back at action " << k;
    if (was == 0 && is >= 1) touched = static_cast<int>(k);
    if (was <= 1 && is == 2) released = static_cast<int>(k);
    const TaskAction& a = task.action(sol.actions[k]);
    if (was == 1 && a.dimension == walk && a.delta < 0) ++backWhileHeld;
  }
  ASSERT_GE(touched, 0);
  ASSERT_GE(released, touched);
  EXPECT_GE(backWhileHeld, 1);
  EXPECT_LT(task.space().coordinate(sol.states[released + 1], walk), start) << "let go behind the start";
  EXPECT_EQ(task.doorLevel(sol.states.back()), 2);
}

TEST(PulledDoor, TheShortestWayThroughStepsBackFirst) {
  for (const Control c : {Control::kFk, Control::kIk}) {
    const DoorTask task(makeBiped(), withControl(c), pulledScene());
    const Solution best = shortestSolution(task);
    SCOPED_TRACE(controlName(c));
    expectSteppedBackFirst(task, best);
    std::string why;
    EXPECT_TRUE(validateSolution(task, best.actions, &why)) << why;
  }
  // The same room with the door swinging away: no step back is needed (or shorter).
  learn::DoorSceneOptions away = pulledScene();
  away.swing_toward = false;
  const DoorTask push(makeBiped(), withControl(Control::kFk), away);
  const DoorTask pull(makeBiped(), withControl(Control::kFk), pulledScene());
  EXPECT_LT(shortestSolution(push).actions.size(), shortestSolution(pull).actions.size());
}

TEST(PulledDoor, ALowKnobOutOfReachTwoStepsBackIsUnsolvable) {
  // At 1.0 m the knob cannot be held from where the body is clear of the swing.
  const DoorTask task(makeBiped(), withControl(Control::kFk), pulledScene(1.0f));
  EXPECT_EQ(searchShortest(task).result, SearchResult::kNone);
}

TEST(PulledDoor, LearnedAndBakedTheHandHoldsTheKnobUntilItLetsGo) {
  for (const Control c : {Control::kFk, Control::kIk}) {
    SCOPED_TRACE(controlName(c));
    const DoorTask task(makeBiped(), withControl(c), pulledScene());
    TrainingOptions t;
    t.seed = 1;
    const TrainingResult r = train(task, t);
    ASSERT_TRUE(r.solved);
    expectSteppedBackFirst(task, r.solution);
    const Verification v = verifyRecorded(task, recordSolution(task, r.solution));
    EXPECT_TRUE(v.ok) << v.why;

    BakeReport rep;
    const MotionClip clip = bakeSolution(task, r.solution, {}, &rep);
    EXPECT_EQ(rep.first_collision_frame, -1) << rep.first_collision;
    EXPECT_LE(rep.max_foot_slide_m, 0.01f);  // the feet step back first as the body pulls
    ASSERT_GT(rep.touch_frame, 0);
    ASSERT_GT(rep.release_frame, rep.touch_frame);
    ASSERT_GT(rep.door_open_frame, rep.release_frame);
    EXPECT_EQ(clip.hinge(rep.touch_frame, 0), 0.0f);
    EXPECT_GT(clip.hinge(rep.release_frame, 0), 0.3f);  // pulled open some way before it is let go
    EXPECT_NEAR(clip.hinge(rep.door_open_frame, 0), task.doorOpenRadians(), 1e-5f);
    EXPECT_NEAR(clip.hinge(clip.frameCount() - 1, 0), task.doorOpenRadians(), 1e-5f);
    // From the touch to the release the wrist holds the knob: within the grasp margin of its
    // grip (where the touch left it, then the task's), as in the learned states.
    Pose pose(task.skeleton());
    const Scene& scene = task.world().scene();
    auto offset = [&](int f) {
      poseAtFrame(task.skeleton(), clip, f, pose);
      const float a[1] = {clip.hinge(f, 0)};
      const Obb knob = worldBox(scene, task.knob(), std::span<const float>(a, 1));
      // In the door's frame: undo the door's turn.
      const glm::quat turn = glm::angleAxis(a[0], scene.hinges[0].axis);
      return glm::inverse(turn) * (pose.world[task.arm().end].translation - knob.center);
    };
    const glm::vec3 touch = offset(rep.touch_frame);
    float worst = 0.0f;
    for (int f = rep.touch_frame; f <= rep.release_frame; ++f) {
      const glm::vec3 at = offset(f);
      const float d = std::min(glm::distance(at, touch), glm::distance(at, task.grip()));
      worst = std::max(worst, d);
      EXPECT_LE(d, task.options().grasp_margin_m + 1e-3f) << "frame " << f;
    }
    EXPECT_LT(worst, task.options().grasp_margin_m);
    // Nothing jumps: from one frame to the next, the door's turn and the wrist's move change by
    // little (a jump of 8 cm in one frame changes the move by 8 cm; the eased moves, by about 2).
    std::vector<glm::vec3> wrist;
    for (int f = 0; f < clip.frameCount(); ++f) {
      poseAtFrame(task.skeleton(), clip, f, pose);
      wrist.push_back(pose.world[task.arm().end].translation);
    }
    float turn = 0.0f, move = 0.0f;
    for (int f = 1; f + 1 < clip.frameCount(); ++f) {
      turn = std::max(turn, std::fabs(clip.hinge(f + 1, 0) - 2.0f * clip.hinge(f, 0) + clip.hinge(f - 1, 0)));
      move = std::max(move, glm::length(wrist[f + 1] - 2.0f * wrist[f] + wrist[f - 1]));
    }
    EXPECT_LE(turn, 0.08f);  // measured: 0.013 fk, 0.045 ik; the door jumping 0.095 rad open at the first held frame broke it
    EXPECT_LE(move, 0.03f);  // measured: 0.019 fk, 0.023 ik; the wrist jumping 8 cm broke it
  }
}

// Every frame the bake plays of a pulled door held (the hand on the knob, the door following
// it, the feet stepping back) and let go of (the hand dropping, the door swinging on past the
// arm, the arm back) is checked while learning: every solution found bakes clean, for short and
// tall bodies on their own grids (as kine learn builds them). Checking the states only, the
// 1.40 m Biped's fk finds one whose toe meets the door as it pulls it (the check this test
// guards: without it, the test fails).
TEST(PulledDoor, EverySolutionFoundBakesCleanForEveryBody) {
  struct Case {
    float height;
    Control control;
  };
  int solved = 0;
  for (const Case& c : {Case{1.40f, Control::kFk}, Case{1.60f, Control::kIk}, Case{1.90f, Control::kIk}}) {
    SCOPED_TRACE(std::to_string(c.height) + " m " + controlName(c.control));
    BipedOptions b;
    b.height = c.height;
    const Skeleton skeleton = makeBiped(b);
    const BodyGrid grid = followBody(skeleton, withControl(c.control), pulledScene());
    for (const bool frames : {true, false}) {
      if (!frames && c.height != 1.40f) continue;
      DoorTaskOptions o = grid.task;
      o.check_frames = frames;
      const DoorTask task(skeleton, o, grid.scene);
      TrainingOptions t;
      t.seed = 1;
      const TrainingResult r = train(task, t);
      ASSERT_TRUE(r.solved);
      BakeReport rep;
      bakeSolution(task, r.solution, {}, &rep);
      if (frames) {
        ++solved;
        EXPECT_EQ(rep.first_collision_frame, -1) << rep.first_collision;
        EXPECT_GT(rep.release_frame, rep.touch_frame);
      } else {
        EXPECT_GE(rep.first_collision_frame, 0) << "the states-only check found a clean solution here: the guard is untested";
      }
    }
  }
  EXPECT_EQ(solved, 3);
}

}  // namespace
}  // namespace kine::learn
