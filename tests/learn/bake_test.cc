// Baking: timing of each kind of action, planted stance feet, the door swing, and
// collision-free frames for every control's learned solution.
#include "learn/bake.h"
#include "learn/door_task.h"

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "kine/biped.h"

namespace kine::learn {
namespace {

struct Baked {
  DoorTask task;
  TrainingResult result;
  BakeReport report;
  MotionClip clip;
  explicit Baked(Control c, std::uint64_t seed = 1)
      : task(makeBiped(), DoorTaskOptions{c}), result(train(task, [&] {
          TrainingOptions o;
          o.seed = seed;
          return o;
        }())),
        clip(bakeSolution(task, result.solution, {}, &report)) {}
};

TEST(Bake, EveryControlsSolutionIsCollisionFreeAtEveryFrame) {
  for (const Control c : {Control::kFk, Control::kIk, Control::kFk6}) {
    const Baked b(c);
    ASSERT_TRUE(b.result.solved);
    EXPECT_EQ(b.report.first_collision_frame, -1) << controlName(c) << ": " << b.report.first_collision;
    EXPECT_GT(b.report.touch_frame, 0);
    EXPECT_GT(b.report.door_open_frame, b.report.touch_frame);
    EXPECT_LE(b.report.max_foot_slide_m, 0.01f) << controlName(c);
    EXPECT_EQ(b.clip.jointCount(), b.task.skeleton().jointCount());
  }
}

// The door may open at the end of a step (the palm, held out, walks onto the knob): the hand
// may meet the knob and the panel during that step, as on the arm move that reaches it, and
// the touch is at its end. (A room with a hall wall beyond the door and a crate, where seed 10
// learns such a step.)
TEST(Bake, ADoorOpenedByAStepIsCollisionFreeWithItsTouchAtTheStepsEnd) {
  learn::DoorSceneOptions scene;
  learn::SceneWall hall;
  hall.name = "hall";
  hall.distance = 1.9f;
  hall.doorway_offset = 0.1f;
  scene.walls.push_back(hall);
  scene.obstacles.push_back({"crate", Obb{{-0.9f, 0.25f, 0.2f}, glm::mat3(glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 1, 0))), {0.2f, 0.25f, 0.2f}}});
  const DoorTask task(makeBiped(), DoorTaskOptions{}, scene);
  TrainingOptions training;
  training.seed = 10;
  const TrainingResult r = train(task, training);
  ASSERT_TRUE(r.solved);
  int opening = -1;
  for (std::size_t k = 0; k < r.solution.actions.size(); ++k) {
    if (r.solution.event[k + 1] && !r.solution.event[k]) opening = r.solution.actions[k];
  }
  ASSERT_GE(opening, 0);
  ASSERT_EQ(task.action(opening).dimension, task.walkDimension()) << "the door opens on '" << task.action(opening).name << "', not on a step";
  BakeReport report;
  const MotionClip clip = bakeSolution(task, r.solution, {}, &report);
  EXPECT_EQ(report.first_collision_frame, -1) << report.first_collision;
  EXPECT_GT(report.touch_frame, 0);
  EXPECT_GT(report.door_open_frame, report.touch_frame);
  EXPECT_EQ(clip.frameCount(), report.frames);
}

TEST(Bake, TimingFollowsTheOptions) {
  const Baked b(Control::kFk);
  const BakeOptions o;
  int walks = 0, arms = 0;
  for (int a : b.result.solution.actions) (b.task.action(a).dimension == b.task.walkDimension() ? walks : arms)++;
  const int expected = 1 + 2 * 9 + arms * 8 + walks * 15 + 24;  // holds 0.3 s, 0.25 s per joint step, 0.5 s per walk, 0.8 s door
  EXPECT_EQ(b.clip.frameCount(), expected);
  EXPECT_FLOAT_EQ(b.clip.frameTime(), 1.0f / 30.0f);
  // The door is closed until the touch, open after the swing.
  EXPECT_EQ(b.clip.hinge(b.report.touch_frame, 0), 0.0f);
  EXPECT_NEAR(b.clip.hinge(b.report.door_open_frame, 0), b.task.doorOpenRadians(), 1e-6f);
  EXPECT_NEAR(b.clip.hinge(b.clip.frameCount() - 1, 0), b.task.doorOpenRadians(), 1e-6f);
}

TEST(Bake, WalkingPlantsTheStanceFootAndLiftsTheSwingFoot) {
  const Baked b(Control::kFk);
  const Skeleton& s = b.task.skeleton();
  const int lf = s.find("Bip01 L Foot"), rf = s.find("Bip01 R Foot");
  const std::vector<glm::vec3> w = worldPositions(s, b.clip);
  const int n = s.jointCount(), last = b.clip.frameCount() - 1;
  const glm::vec3 l0 = w[lf], r0 = w[rf], l1 = w[last * n + lf], r1 = w[last * n + rf];
  int walks = 0;
  for (int a : b.result.solution.actions) walks += b.task.action(a).dimension == b.task.walkDimension() ? b.task.action(a).delta : 0;
  // Both feet end as many steps ahead as the walk actions say.
  EXPECT_NEAR(l1.z - l0.z, 0.35f * walks, 1e-4f);
  EXPECT_NEAR(r1.z - r0.z, 0.35f * walks, 1e-4f);
  float liftL = 0, liftR = 0;
  for (int f = 0; f <= last; ++f) {
    liftL = std::max(liftL, w[f * n + lf].y - l0.y);
    liftR = std::max(liftR, w[f * n + rf].y - r0.y);
    // Feet never sink into the floor.
    EXPECT_GT(w[f * n + lf].y, l0.y - 1e-4f);
  }
  EXPECT_GT(liftL, 0.03f);
  EXPECT_GT(liftR, 0.03f);
  // The other arm hangs by the body the whole time.
  const int lh = s.find("Bip01 L Hand");
  for (int f = 0; f <= last; ++f) EXPECT_LT(w[f * n + lh].y, 1.0f);
}

TEST(Bake, BadOptionsAndForeignSolutionsAreRejected) {
  const Baked b(Control::kFk);
  BakeOptions o;
  o.fps = 0;
  EXPECT_THROW(bakeSolution(b.task, b.result.solution, o), std::invalid_argument);
  Solution wrong = b.result.solution;
  wrong.states.pop_back();
  EXPECT_THROW(bakeSolution(b.task, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace kine::learn
