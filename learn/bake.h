// Baking a learned solution into a motion clip: every low-level action becomes a smooth,
// eased transition; a walk action becomes a procedural step cycle with the stance foot
// planted by two-bone leg IK; after the palm reaches the knob the door swings open while the
// character waits (a pulled door: the hand holds the knob by IK while the door follows it, then
// lets go, and the door swings open past the hanging arm); the grasp closes the fingers on the object, which then goes with the hand. The other arm hangs relaxed throughout (or moves as its state says, both arms driven). The bake reports foot slide and
// checks every frame for collisions with the scene.
#pragma once

#include <string>

#include "kine/motion_clip.h"
#include "learn/perform.h"
#include "learn/recorded.h"
#include "learn/task.h"
#include "learn/trainer.h"

namespace kine::learn {

struct BakeOptions {
  float fps = kBakeFps;
  float joint_step_seconds = kJointStepSeconds;  // one joint step (20 degrees)
  float palm_step_seconds = kPalmStepSeconds;    // one palm step (5 cm)
  float walk_step_seconds = kWalkStepSeconds;    // one walking step (35 cm), both feet
  float door_swing_seconds = kDoorSwingSeconds;  // the door swinging open after the touch
  float grasp_seconds = 0.4f;         // the hand closing on the object, which slides into it
  float hold_seconds = 0.3f;          // still frames before the first and after the last action
  float step_height_m = kStepHeightM; // how high the swing foot lifts
  float pelvis_drop_m = kStepPelvisDropM;  // how far the hips sink mid-step, so the legs can reach
};
void validate(const BakeOptions& options);

struct BakeReport {
  int frames = 0;
  float duration_seconds = 0.0f;
  int touch_frame = -1;             // the palm reaches the knob; grab: the hand has closed on the object
  int door_open_frame = -1;         // the door has finished swinging
  int release_frame = -1;           // a pulled door: the last frame the hand holds it (it lets go after)
  float max_foot_slide_m = 0.0f;    // largest drift of a planted foot within one stance
  int first_collision_frame = -1;   // -1: every frame is collision-free
  std::string first_collision;      // "Bip01 R Forearm / door"
};

// Throws std::invalid_argument for bad options or a solution that is not of this task.
// The clip has one scene track per hinge of the task's scene (the door) and one per mover
// (grab: the object, which slides into the closing hand and then goes with it).
MotionClip bakeSolution(const Task& task, const Solution& solution, const BakeOptions& options = {},
                        BakeReport* report = nullptr);
// The same from recorded poses (what action.json holds): the task serves only as the model (the
// skeleton, the scene, the contact rules and the timing of its actions); nothing is simulated,
// so the poses, edited or not, are what gets baked. bakeSolution(task, s) is
// bakeRecorded(task, recordSolution(task, s)). Throws std::invalid_argument as checkShape().
MotionClip bakeRecorded(const Task& task, const RecordedAction& recorded, const BakeOptions& options = {},
                        BakeReport* report = nullptr);

}  // namespace kine::learn
