// learn/body_grid.h: the door task's grid follows the body. The truths: the paper's grid at the
// 1.75 m Biped (exact); the Biped's proportions, which scale every length with the height, so
// the steps must scale by H / 1.75 (or its inverse); the breadth-first search and an
// independent re-simulation (validateSolution) for solvability at every height, with every
// control, on every shipped door scene, each solution baked collision-free; and the trainer on a
// subset.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/scene_json.h"
#include "kine/biped.h"
#include "learn/bake.h"
#include "learn/body_grid.h"
#include "learn/door_task.h"
#include "learn/trainer.h"

namespace kine::learn {
namespace {

const char* kScenes = KINE_SCENES;

Skeleton biped(float height) {
  BipedOptions o;
  o.height = height;
  return makeBiped(o);
}

float heightAt(int k) { return 1.40f + 0.05f * static_cast<float>(k); }  // k = 0..12: 1.40 to 2.00 m

TaskOptions door(Control control, const learn::DoorSceneOptions& scene = {}) {
  TaskOptions o;
  o.control = control;
  o.arm = scene.hinge_on_left ? Side::kRight : Side::kLeft;
  return o;
}

TEST(BodyGrid, TheDefaultBipedKeepsThePapersGridOnEveryShippedDoor) {
  const Skeleton b = biped(1.75f);
  for (const char* file : {"", "door.json", "furnished.json", "pull.json", "two_rooms.json"}) {
    const learn::DoorSceneOptions scene = *file ? formats::readSceneJson(std::string(kScenes) + "/" + file) : learn::DoorSceneOptions{};
    for (Control c : {Control::kFk, Control::kIk, Control::kFk6}) {
      const BodyGrid g = followBody(b, door(c, scene), scene);
      SCOPED_TRACE(std::string(file) + " " + controlName(c));
      EXPECT_EQ(g.task.step_degrees, 20.0f);
      EXPECT_EQ(g.task.walk_step_m, 0.35f);
      EXPECT_EQ(g.task.palm_step_m, 0.05f);
      EXPECT_EQ(g.task.palm_grid, 16);
      EXPECT_EQ(g.scene.wall_distance, 0.44f);
      EXPECT_FALSE(g.moved);
      EXPECT_TRUE(g.scaled.empty());
    }
  }
}

TEST(BodyGrid, StepsScaleWithTheBodyAsItsProportionsDo) {
  // Every Biped length is a fixed share of the height: the arm and the leg grow by H / 1.75.
  for (float h : {1.40f, 1.60f, 1.90f, 2.00f}) {
    GridGiven start;  // the start is the next test's (its search is slow)
    start.wall_distance = true;
    const BodyGrid g = followBody(biped(h), door(Control::kFk), {}, start);
    const float s = h / 1.75f;
    EXPECT_NEAR(g.task.step_degrees, 20.0f / s, 1e-3f) << h;
    EXPECT_NEAR(g.task.walk_step_m, 0.35f * s, 1e-5f) << h;
    EXPECT_EQ(g.task.palm_step_m, 0.05f) << h;
    EXPECT_EQ(g.task.palm_grid, static_cast<int>(std::lround(16.0f * s))) << h;
    EXPECT_EQ(g.scaled.size(), 2u) << h;  // and each is said: joint step, walk step (ik: the palm grid for the joint step)
  }
}

TEST(BodyGrid, TheStartFollowsTheReachAtTheKnobsHeight) {
  // The straight arm's horizontal reach at the knob's height, from the Biped's ratios
  // (shoulder 0.818 H, upper arm 0.186 H + forearm 0.146 H), against the reference's.
  const auto forward = [](float h, float knob) {
    const float arm = (0.186f + 0.146f) * h, drop = 0.818f * h - knob;
    return std::sqrt(arm * arm - drop * drop);
  };
  for (float h : {1.50f, 1.85f}) {
    const BodyGrid g = followBody(biped(h), door(Control::kIk), {});
    EXPECT_NEAR(g.reach_wall_m, 0.44f + forward(h, 1.0f) - forward(1.75f, 1.0f), 0.01f) << h;
    EXPECT_NEAR(g.scene.wall_distance, g.reach_wall_m, kStartSearchM + 1e-4f) << h;
  }
}

TEST(BodyGrid, ValuesTheUserGaveAreKept) {
  TaskOptions o = door(Control::kFk);
  o.step_degrees = 15.0f;
  o.walk_step_m = 0.30f;
  o.palm_grid = 12;
  learn::DoorSceneOptions scene;
  scene.wall_distance = 0.5f;
  GridGiven given;
  given.step_degrees = given.walk_step = given.palm_grid = given.wall_distance = true;
  const BodyGrid g = followBody(biped(1.95f), o, scene, given);
  EXPECT_EQ(g.task.step_degrees, 15.0f);
  EXPECT_EQ(g.task.walk_step_m, 0.30f);
  EXPECT_EQ(g.task.palm_grid, 12);
  EXPECT_EQ(g.scene.wall_distance, 0.5f);
  EXPECT_TRUE(g.scaled.empty());
  // Only the walk given: the rest still follows the body.
  GridGiven walk;
  walk.walk_step = true;
  const BodyGrid h = followBody(biped(1.95f), o, {}, walk);
  EXPECT_EQ(h.task.walk_step_m, 0.30f);
  EXPECT_NE(h.task.step_degrees, 15.0f);
}

// fk6's states hold fk's (twist and hand flexion at 0): an fk solution, replayed by action
// name on the fk6 task and re-simulated from scratch, shows fk6 solvable without its 2 to 4
// million state search.
bool solvesAsFk6(const Skeleton& s, const BodyGrid& g, const Task& fk, const Solution& sol, std::string* why) {
  TaskOptions o = g.task;
  o.control = Control::kFk6;
  const DoorTask fk6(s, o, g.scene);
  std::vector<int> actions;
  for (int a : sol.actions) {
    int match = -1;
    for (int b = 0; b < fk6.actionCount(); ++b) {
      if (fk6.action(b).name == fk.action(a).name) match = b;
    }
    if (match < 0) return false;
    actions.push_back(match);
  }
  return validateSolution(fk6, actions, why);
}

TEST(BodyGrid, EveryHeightSolvesEveryControlOnTheShippedDoors) {
  // door.json is the default scene.
  const learn::DoorSceneOptions shipped = formats::readSceneJson(std::string(kScenes) + "/door.json");
  EXPECT_EQ(formats::sceneToJson(shipped), formats::sceneToJson(learn::DoorSceneOptions{}));
  // The ends of the range and 1.95 m on the default door, one end on each other shipped door:
  // the search over every frame the bake plays makes each a few seconds (the sweep of every
  // 5 cm is a table in the commit that added this test, not part of the suite).
  for (const char* file : {"", "furnished.json", "pull.json", "two_rooms.json"}) {
    const learn::DoorSceneOptions scene = *file ? formats::readSceneJson(std::string(kScenes) + "/" + file) : learn::DoorSceneOptions{};
    const bool pull = std::string(file) == "pull.json";
    const std::vector<int> heights = !*file ? std::vector<int>{0, 11, 12}
                                     : pull ? std::vector<int>{0, 12}
                                     : std::string(file) == "furnished.json" ? std::vector<int>{12}
                                                                              : std::vector<int>{0};
    for (int k : heights) {
      const float h = heightAt(k);
      const Skeleton s = biped(h);
      char where[64];
      std::snprintf(where, sizeof where, "%s at %.2f m", *file ? file : "default door", h);
      // The limits of the model (docs/scene-file.md): the tallest Bipeds cannot pull open the
      // door with its knob at 1.10 m. They have to hold the knob from where the body is clear of
      // the swing, and the wrist does not reach that far down and ahead: at 2.00 m from no start
      // at all (the start does not matter to that), at 1.95 m with the 5 cm palm grid.
      // One grid for both controls: the start is one from which fk and ik both solve when there is one.
      const BodyGrid fkGrid = followBody(s, door(Control::kFk, scene), scene);
      for (Control c : {Control::kFk, Control::kIk}) {
        SCOPED_TRACE(std::string(where) + ", " + controlName(c));
        const bool limit = pull && k == 12;
        const BodyGrid g = c == Control::kFk || fkGrid.every_control || limit ? fkGrid : followBody(s, door(c, scene), scene);
        TaskOptions o = g.task;
        o.control = c;
        if (limit) {
          // Unsolvable (or, ik at fk's start, not even a start clear of the door), and said in figures.
          try {
            const DoorTask task(s, o, g.scene);
            EXPECT_EQ(searchShortest(task).result, SearchResult::kNone);
          } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("start clear"), std::string::npos) << e.what();
          }
          const DoorTask fkTask(s, g.task, g.scene);
          const std::string why = reachReason(s, o, g.scene, fkTask.knobPosition());
          char shoulder[32];
          std::snprintf(shoulder, sizeof shoulder, "shoulder %.2f m high", 0.818 * h);
          EXPECT_NE(why.find(shoulder), std::string::npos) << why;
          EXPECT_NE(why.find("knob is 1.10 m high"), std::string::npos) << why;
          continue;
        }
        const DoorTask task(s, o, g.scene);
        const ShortestSearch found = searchShortest(task);
        ASSERT_EQ(found.result, SearchResult::kFound);
        std::string why;
        EXPECT_TRUE(validateSolution(task, found.solution.actions, &why)) << why;
        BakeReport report;
        bakeSolution(task, found.solution, {}, &report);
        EXPECT_EQ(report.first_collision_frame, -1) << "baked: " << report.first_collision;
        if (c == Control::kFk) {
          EXPECT_TRUE(solvesAsFk6(s, g, task, found.solution, &why)) << "fk6: " << why;
        }
      }
    }
  }
}

TEST(BodyGrid, LearnedActionsSolveAtTheTallest) {
  // The trainer, seeds 1-3, every control, at the tallest,
  // on the default door; each solution bakes collision-free (the learner checks what the bake
  // plays).
  for (float h : {2.00f}) {
    const Skeleton s = biped(h);
    for (Control c : {Control::kFk, Control::kIk, Control::kFk6}) {
      const BodyGrid g = followBody(s, door(c), {});
      const DoorTask task(s, g.task, g.scene);
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        TrainingOptions t;
        t.seed = seed;
        const TrainingResult r = train(task, t);
        SCOPED_TRACE(std::to_string(h) + " m, " + controlName(c) + ", seed " + std::to_string(seed));
        ASSERT_TRUE(r.solved);
        std::string why;
        EXPECT_TRUE(validateSolution(task, r.solution.actions, &why)) << why;
        BakeReport report;
        bakeSolution(task, r.solution, {}, &report);
        EXPECT_EQ(report.first_collision_frame, -1) << report.first_collision;
      }
    }
  }
}

}  // namespace
}  // namespace kine::learn
