// learn/recorded.h: the poses a solution passes through, taken once (recordSolution), replayed
// (replayActions) and checked (verifyRecorded, checkShape). The truths are the task's own state
// decoding (rootPosition, armAngles), the skeleton's limits and the walk step's length.
#include "learn/recorded.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "learn/door_task.h"
#include "learn/grab_task.h"
#include "learn/trainer.h"

namespace kine::learn {
namespace {

struct Door {
  DoorTask task{makeBiped(), TaskOptions{}, learn::DoorSceneOptions{}};
  Solution shortest = shortestSolution(task);
};

const Door& door() {
  static const Door d;
  return d;
}

int actionNamed(const Task& task, const std::string& name) {
  for (int a = 0; a < task.actionCount(); ++a) {
    if (task.action(a).name == name) return a;
  }
  return -1;
}

TEST(RecordSolution, OnePosePerStateWithTheStatesRootArmAndEvent) {
  const Door& d = door();
  ASSERT_TRUE(d.shortest.reaches_goal);
  const RecordedAction r = recordSolution(d.task, d.shortest);
  ASSERT_EQ(r.poses.size(), d.shortest.states.size());
  EXPECT_EQ(r.actions, d.shortest.actions);
  EXPECT_TRUE(r.reaches_goal);
  const Skeleton& s = d.task.skeleton();
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    const RecordedPose& p = r.poses[k];
    const StateIndex state = d.shortest.states[k];
    EXPECT_EQ(p.root, d.task.rootPosition(state)) << k;
    EXPECT_EQ(p.event, d.shortest.event[k] != 0) << k;
    EXPECT_FALSE(p.held) << k;        // a door that swings away is never held
    EXPECT_FALSE(p.has_object) << k;  // the door task moves no object
    // The acting arm: upper arm, forearm, hand, as the state decodes.
    ASSERT_EQ(p.joints.size(), 3u);
    float upper[3], middle, hand[3];
    d.task.armAngles(state, upper, middle, hand);
    EXPECT_EQ(p.joints[0].joint, d.task.arm().upper);
    EXPECT_EQ(p.joints[1].joint, d.task.arm().middle);
    EXPECT_EQ(p.joints[2].joint, d.task.arm().end);
    for (int c = 0; c < p.joints[0].count; ++c) EXPECT_EQ(p.joints[0].radians[c], upper[c]) << k;
    EXPECT_EQ(p.joints[1].radians[0], middle) << k;
    for (int c = 0; c < p.joints[2].count; ++c) EXPECT_EQ(p.joints[2].radians[c], hand[c]) << k;
    EXPECT_EQ(p.joints[0].count, static_cast<int>(s.dofs(d.task.arm().upper).size()));
  }
  // A walking step moves the root by one step along +Z and nothing else.
  for (std::size_t k = 0; k < r.actions.size(); ++k) {
    if (d.task.action(r.actions[k]).dimension != d.task.walkDimension()) continue;
    EXPECT_NEAR(std::fabs(r.poses[k + 1].root.z - r.poses[k].root.z), d.task.options().walk_step_m, 1e-6) << k;
  }
}

TEST(RecordSolution, TheOtherArmHangsAtTheLowerLimitOfItsAbduction) {
  const Door& d = door();
  const RecordedAction r = recordSolution(d.task, d.shortest);
  ASSERT_EQ(r.fixed.size(), 1u);
  const Skeleton& s = d.task.skeleton();
  const JointAngles& hanging = r.fixed[0];
  EXPECT_EQ(s.name(hanging.joint), "Bip01 L UpperArm");
  for (int k = 0; k < hanging.count; ++k) {
    const Dof& dof = s.dofs(hanging.joint)[k];
    EXPECT_EQ(hanging.radians[k], dof.name == "abduction" ? dof.min_radians : 0.0f) << dof.name;
  }
  // Both arms driven: nothing is fixed, and each pose records both arms.
  TaskOptions both;
  both.both_arms = true;
  const DoorTask two(makeBiped(), both);
  const RecordedAction start = recordSolution(two, Solution{{}, {two.startState()}, {0}, false});
  EXPECT_TRUE(start.fixed.empty());
  EXPECT_EQ(start.poses[0].joints.size(), 6u);
}

TEST(RecordSolution, RejectsASolutionOfTheWrongShape) {
  const Door& d = door();
  Solution broken = d.shortest;
  broken.event.pop_back();
  EXPECT_THROW(recordSolution(d.task, broken), std::invalid_argument);
  broken = d.shortest;
  broken.states.pop_back();
  EXPECT_THROW(recordSolution(d.task, broken), std::invalid_argument);
}

TEST(RecordSolution, AGrabRecordsWhereTheObjectIs) {
  learn::DoorSceneOptions s;
  s.wall_distance = 2.0f;
  learn::SceneBox table, cup;
  table.name = "table";
  table.box.center = {-0.2f, 0.45f, 0.87f};
  table.box.half_extents = {0.5f, 0.45f, 0.25f};
  cup.name = "cup";
  cup.box.center = {-0.22f, 0.95f, 0.70f};
  cup.box.half_extents = {0.04f, 0.05f, 0.04f};
  s.obstacles = {table, cup};
  TaskOptions o;
  o.kind = TaskKind::kGrab;
  o.control = Control::kIk;
  const GrabTask task(makeBiped(), o, s);
  const RecordedAction r = recordSolution(task, Solution{{}, {task.startState()}, {0}, false});
  ASSERT_EQ(r.poses.size(), 1u);
  EXPECT_TRUE(r.poses[0].has_object);
  EXPECT_EQ(r.poses[0].object, task.objectRest());
}

TEST(ReplayActions, ReproducesTheSolutionItWasGiven) {
  const Door& d = door();
  const Replay r = replayActions(d.task, d.shortest.actions);
  EXPECT_EQ(r.failed, -1);
  EXPECT_EQ(r.solution.states, d.shortest.states);
  EXPECT_EQ(r.solution.event, d.shortest.event);
  EXPECT_TRUE(r.solution.reaches_goal);
}

TEST(ReplayActions, StopsAtTheFirstIllegalMove) {
  const Door& d = door();
  // From the start the arm hangs at the lower limit of its abduction: lowering it further enters
  // the forbidden value past the range.
  const int down = actionNamed(d.task, "arm down");
  ASSERT_GE(down, 0);
  const Replay r = replayActions(d.task, {down, down});
  EXPECT_EQ(r.failed, 0);
  EXPECT_FALSE(r.goal_before_end);
  EXPECT_EQ(r.solution.states.size(), 1u);
  // Actions after the goal: the goal is said as reached too early.
  std::vector<int> longer = d.shortest.actions;
  longer.push_back(longer.back());
  const Replay after = replayActions(d.task, longer);
  EXPECT_EQ(after.failed, static_cast<int>(d.shortest.actions.size()) - 1);
  EXPECT_TRUE(after.goal_before_end);
}

TEST(VerifyRecorded, AcceptsTheRecordingAndNamesTheFirstPoseEdited) {
  const Door& d = door();
  RecordedAction r = recordSolution(d.task, d.shortest);
  EXPECT_TRUE(verifyRecorded(d.task, r).ok);
  r.poses[2].root.z += 0.1f;
  const Verification v = verifyRecorded(d.task, r);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.step, 2);
  EXPECT_NE(v.why.find("the root is at"), std::string::npos) << v.why;
}

TEST(CheckShape, RejectsWhatCannotBeBaked) {
  const Door& d = door();
  RecordedAction r = recordSolution(d.task, d.shortest);
  EXPECT_NO_THROW(checkShape(d.task, r));
  RecordedAction outOfRange = r;
  outOfRange.actions[0] = d.task.actionCount();
  EXPECT_THROW(checkShape(d.task, outOfRange), std::invalid_argument);
  RecordedAction fewer = r;
  fewer.poses.pop_back();
  EXPECT_THROW(checkShape(d.task, fewer), std::invalid_argument);
  RecordedAction otherJoints = r;
  otherJoints.poses[1].joints.pop_back();
  EXPECT_THROW(checkShape(d.task, otherJoints), std::invalid_argument);
}

}  // namespace
}  // namespace kine::learn
