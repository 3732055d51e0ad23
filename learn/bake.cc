#include "learn/bake.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kine/ik.h"
#include "kine/rig/biped_names.h"
#include "learn/door_task.h"
#include "learn/grab_task.h"
#include "learn/perform.h"

namespace kine::learn {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// kLetGo, kArmBack: a pulled door let go of: the arm drops from the knob to hang while the door
// swings open (kDoor), then takes the pose the state records.
enum class SegmentKind { kHold, kArm, kWalk, kDoor, kGrasp, kLetGo, kArmBack };

struct Segment {
  SegmentKind kind = SegmentKind::kHold;
  int from = 0, to = 0;  // recorded poses
  int frames = 1;
  bool opens_door = false;  // the door swing follows this arm segment (the door's event)
  bool reaches_object = false;  // the grasp follows this segment (an arm move or a step)
};

using Joints = std::vector<JointAngles>;

void mix(const Joints& a, const Joints& b, float t, Joints& m) {
  m = a;
  for (std::size_t j = 0; j < a.size(); ++j) {
    for (int k = 0; k < a[j].count; ++k) m[j].radians[k] = a[j].radians[k] + (b[j].radians[k] - a[j].radians[k]) * t;
  }
}

}  // namespace

void validate(const BakeOptions& o) {
  auto positive = [](const char* name, float v) {
    if (!(v > 0.0f) || !std::isfinite(v)) throw std::invalid_argument(std::string(name) + ": expected a positive value, got " + std::to_string(v));
  };
  positive("fps", o.fps);
  if (o.fps > 1000.0f) throw std::invalid_argument("fps: expected at most 1000, got " + std::to_string(o.fps));
  positive("joint_step_seconds", o.joint_step_seconds);
  positive("palm_step_seconds", o.palm_step_seconds);
  positive("walk_step_seconds", o.walk_step_seconds);
  positive("door_swing_seconds", o.door_swing_seconds);
  positive("grasp_seconds", o.grasp_seconds);
  if (!(o.hold_seconds >= 0.0f)) throw std::invalid_argument("hold_seconds: expected >= 0");
  if (!(o.step_height_m >= 0.0f && o.step_height_m < 0.5f)) throw std::invalid_argument("step_height_m: expected [0, 0.5)");
  if (!(o.pelvis_drop_m >= 0.0f && o.pelvis_drop_m < 0.5f)) throw std::invalid_argument("pelvis_drop_m: expected [0, 0.5)");
}

MotionClip bakeSolution(const Task& task, const Solution& sol, const BakeOptions& o, BakeReport* report) {
  validate(o);
  if (sol.states.size() != sol.actions.size() + 1 || sol.event.size() != sol.states.size()) {
    throw std::invalid_argument("bake: expected one more state than actions, and an event flag per state");
  }
  for (StateIndex s : sol.states) {
    if (s < 0 || s >= task.stateCount()) throw std::invalid_argument("bake: a state of the solution is not a state of the task");
  }
  return bakeRecorded(task, recordSolution(task, sol), o, report);
}

MotionClip bakeRecorded(const Task& task, const RecordedAction& rec, const BakeOptions& o, BakeReport* report) {
  validate(o);
  checkShape(task, rec);
  const DoorTask* doorTask = dynamic_cast<const DoorTask*>(&task);
  const bool pulled = doorTask && doorTask->pulled();
  const GrabTask* grabTask = dynamic_cast<const GrabTask*>(&task);
  const StateSpace& space = task.space();
  const std::vector<RecordedPose>& poses = rec.poses;
  const Skeleton& skel = task.skeleton();

  // 1. The timeline.
  std::vector<Segment> segments;
  const int holdFrames = static_cast<int>(std::lround(o.hold_seconds * o.fps));
  const int last = static_cast<int>(poses.size()) - 1;
  if (holdFrames > 0) segments.push_back({SegmentKind::kHold, 0, 0, holdFrames, false});
  for (std::size_t k = 0; k < rec.actions.size(); ++k) {
    const TaskAction& a = task.action(rec.actions[k]);
    const Dimension& dim = space.dimension(a.dimension);
    Segment seg;
    seg.from = static_cast<int>(k);
    seg.to = static_cast<int>(k) + 1;
    if (dim.kind == DimensionKind::kEvent) {
      seg.kind = SegmentKind::kGrasp;  // the hand closes on the object
      seg.frames = framesFor(o.grasp_seconds, o.fps);
      if (!segments.empty()) segments.back().reaches_object = true;  // the move (an arm's or a step) that brings the hand there
    } else {
      seg.kind = dim.kind == DimensionKind::kWalk ? SegmentKind::kWalk : SegmentKind::kArm;
      seg.frames = moveFrames(dim.kind, dim.step, o.fps, o.joint_step_seconds, o.palm_step_seconds, o.walk_step_seconds);
    }
    seg.opens_door = doorTask && poses[k + 1].event && !poses[k].event;
    segments.push_back(seg);
    if (pulled) {
      // A pulled door swings open when the hand lets go of it (it has held it up to here).
      if (poses[k + 1].event && !poses[k + 1].held && (poses[k].held || !poses[k].event)) {
        segments.push_back({SegmentKind::kLetGo, seg.to, seg.to, letGoFrames(o.fps, o.joint_step_seconds), false});
        segments.push_back({SegmentKind::kDoor, seg.to, seg.to, framesFor(o.door_swing_seconds, o.fps), false});
        segments.push_back({SegmentKind::kArmBack, seg.to, seg.to, letGoFrames(o.fps, o.joint_step_seconds), false});
      }
    } else if (seg.opens_door) {
      segments.push_back({SegmentKind::kDoor, seg.to, seg.to, framesFor(o.door_swing_seconds, o.fps), false});
    }
  }
  if (holdFrames > 0) segments.push_back({SegmentKind::kHold, last, last, holdFrames, false});
  int frames = 1;
  for (const Segment& s : segments) frames += s.frames;

  const int hinges = static_cast<int>(task.world().scene().hinges.size());
  const int movers = static_cast<int>(task.world().scene().movers.size());
  RawClip clip = makeRestClip(skel, frames, 1.0f / o.fps, hinges, movers);
  BakeReport rep;
  rep.frames = frames;
  rep.duration_seconds = static_cast<float>(frames - 1) * (1.0f / o.fps);

  // 2. Frames. Feet: world ankle targets; the stance foot stays where it was planted.
  const TwoBoneChain legs[2] = {legChain(skel, Side::kLeft, task.options().root_name),
                                legChain(skel, Side::kRight, task.options().root_name)};
  // A recorded pose: the task's base pose (the other arm hanging), the fixed joints, the moved
  // joints and the root.
  Pose pose(skel);
  auto place = [&](const Joints& joints, const glm::vec3& root) {
    task.poseFor(-1, pose);
    for (const Joints* list : {&rec.fixed, &joints}) {
      for (const JointAngles& j : *list) pose.local_rotations[j.joint] = dofRotation(skel, j.joint, std::span<const float>(j.radians, j.count));
    }
    pose.local_translations[0] = root;
  };
  place(poses.front().joints, poses.front().root);
  forwardKinematics(skel, pose);
  glm::vec3 feet[2] = {pose.world[legs[0].end].translation, pose.world[legs[1].end].translation};
  float door = 0.0f;
  bool doorOpen = false;
  const float openAngle = doorTask ? doorTask->doorOpenRadians() : 0.0f;
  CollisionState cs(task.world());
  cs.body_body = false;
  // Grab: the fingers that curl when the hand closes, how far they have (0 to 1), and how far
  // the object has slid into the hand (0 to 1; 1 and after: carried).
  std::vector<int> fingers;
  if (grabTask) {
    for (int j = 0; j < skel.jointCount(); ++j) {
      bool below = false;
      for (int p = skel.parent(j); p >= 0 && !below; p = skel.parent(p)) below = p == task.arm().end;
      if (!below || skel.dofs(j).size() != 1 || skel.dofs(j)[0].name != "flexion") continue;
      fingers.push_back(j);
    }
  }
  float curl = 0.0f, taken = 0.0f;
  bool holding = false;
  glm::vec3 carryFrom(0.0f);  // the object's offset when the hand closed on it

  // A pulled door: how far the arm holds the knob (0 not, 1 fully; between, blending in or out),
  // the door's angle where the hand holds it (-1: where the hand has pulled it, from the pose),
  // and the last angle it was held at.
  float hold = 0.0f, holdAngle = -1.0f, heldAngle = 0.0f;
  // Where the wrist holds the knob, from its centre with the door closed: where the touch left
  // it, moving over the first held move to the task's grip (where the learned states hold it).
  glm::vec3 grip(0.0f), touchGrip(0.0f);
  auto emit = [&](int f, const Joints& joints, glm::vec3 root, const glm::vec3* footTargets, float doorAngle, bool palmMayTouch,
                  int plantedFoot, const glm::vec3* plant) {
    // The recorded (interpolated) joints and root.
    place(joints, root);
    for (int j : fingers) {
      const float a = curl * std::min(skel.dofs(j)[0].max_radians, 50.0f * kPi / 180.0f);
      pose.local_rotations[j] = dofRotation(skel, j, std::span<const float>(&a, 1));
    }
    forwardKinematics(skel, pose);
    if (footTargets) placeFeet(skel, pose, legs, footTargets);
    if (pulled && hold > 0.0f) {
      // The hand on the knob (two-bone IK), the door where it holds it; blended with the
      // recorded arm while the hand takes hold or lets go.
      const float angle = doorTask->holdFrame(pose, cs, grip, hold, heldAngle, holdAngle);
      heldAngle = angle;
      doorAngle = angle;
      palmMayTouch = true;
    }
    for (int j = 0; j < skel.jointCount(); ++j) clip.rotation(f, j) = pose.local_rotations[j];
    clip.translation(f, 0) = pose.local_translations[0];
    for (int h = 0; h < hinges; ++h) clip.hinge(f, h) = h == 0 && doorTask ? doorAngle : 0.0f;
    if (plant && plantedFoot >= 0) {
      rep.max_foot_slide_m = std::max(rep.max_foot_slide_m, glm::distance(pose.world[legs[plantedFoot].end].translation, *plant));
    }
    if (grabTask) {
      // The object: where it stands, sliding into the closing hand, then carried.
      updateBodyBoxes(task.world(), pose, cs);
      const glm::vec3 offset = !holding ? glm::vec3(0.0f)
                               : taken < 1.0f ? carryFrom * ease(taken)
                                              : grabTask->carriedOffset(cs);
      for (int m = 0; m < movers; ++m) clip.mover(f, m) = offset;
      if (rep.first_collision_frame < 0) {
        updateSceneBoxes(task.world(), cs);
        // Reaching, the hand may touch the object where it then closes on it: the frames of the
        // move that brings it there (kTouching).
        const GrabPhase phase = holding ? GrabPhase::kHolding : palmMayTouch ? GrabPhase::kTouching : GrabPhase::kReaching;
        const GrabTask::Contacts c = grabTask->contacts(cs, phase, &offset);
        if (c.collision) {
          rep.first_collision_frame = f;
          rep.first_collision = grabTask->describe(c);
        }
      }
    } else if (rep.first_collision_frame < 0) {
      // Collisions at this frame.
      cs.hinge_angles[0] = doorAngle;
      updateSceneBoxes(task.world(), cs);
      updateBodyBoxes(task.world(), pose, cs);
      // A pulled door: the hand reaching for, holding or letting go of the knob, the forearm along it may rest on it.
      const DoorPhase phase = pulled && (hold > 0.0f || palmMayTouch) ? DoorPhase::kHeld : palmMayTouch ? DoorPhase::kSwinging : DoorPhase::kOpen;
      const ContactReport r = queryContacts(task.world(), cs, doorTask->contactRules(phase));
      if (r.collision) {
        rep.first_collision_frame = f;
        rep.first_collision = describe(task.world(), r.first);
      }
    }
  };

  emit(0, poses.front().joints, poses.front().root, nullptr, 0.0f, false, -1, nullptr);
  int f = 1;
  Joints between;
  float doorFrom = 0.0f;
  // The joints with the acting arm hanging (a pulled door let go of).
  float hangUpper[3], hangMiddle, hangHand[3];
  task.armAngles(-1, hangUpper, hangMiddle, hangHand);
  Joints hanging;
  auto hangingOf = [&](const Joints& joints) {
    hanging = joints;
    for (JointAngles& j : hanging) {
      const float* from = j.joint == task.arm().upper    ? hangUpper
                          : j.joint == task.arm().middle ? &hangMiddle
                          : j.joint == task.arm().end    ? hangHand
                                                         : nullptr;
      if (from) std::copy(from, from + j.count, j.radians);
    }
    return hanging;
  };
  for (const Segment& seg : segments) {
    const Joints& a0 = poses[seg.from].joints;
    const Joints& a1 = poses[seg.to].joints;
    // A pulled door: the hand holds the knob over the moves from a held pose (and at the end of
    // the clip while the last pose is held); it lets go in the kLetGo segment after.
    const bool heldBefore = pulled && poses[seg.from].held && seg.from != seg.to;
    const bool heldStill = pulled && seg.kind == SegmentKind::kHold && poses[seg.to].held;
    const bool takesHold = heldBefore && (seg.from == 0 || !poses[seg.from - 1].held);
    const glm::vec3 r0 = poses[seg.from].root, r1 = poses[seg.to].root;
    const float d = r1.z - r0.z;
    const glm::vec3 feetStart[2] = {feet[0], feet[1]};
    for (int k = 1; k <= seg.frames; ++k, ++f) {
      const float u = static_cast<float>(k) / static_cast<float>(seg.frames);
      const bool palmMayTouch = doorOpen ? door < openAngle : false;
      if (pulled && seg.kind != SegmentKind::kLetGo) {
        // The hand holds the knob from the touch until it lets go. The wrist holds it where the
        // touch left it, moving to the task's grip over the first held move.
        hold = heldBefore || heldStill ? 1.0f : 0.0f;
        if (takesHold) {
          grip = touchGrip + (doorTask->grip() - touchGrip) * ease(u);
        } else if (heldBefore) {
          grip = doorTask->grip();
        }
        holdAngle = -1.0f;
      }
      switch (seg.kind) {
        case SegmentKind::kLetGo:
          // The hand lets go of the knob where it held it and drops; the door waits.
          if (k == 1) rep.release_frame = f - 1;
          hold = 1.0f - ease(u);
          holdAngle = heldAngle;
          mix(a1, hangingOf(a1), ease(u), between);
          emit(f, between, r1, nullptr, heldAngle, true, -1, nullptr);
          if (k == seg.frames) {
            hold = 0.0f;
            door = heldAngle;
          }
          break;
        case SegmentKind::kArmBack:
          // The door open, the arm takes the pose the state records.
          mix(hangingOf(a1), a1, ease(u), between);
          emit(f, between, r1, nullptr, door, false, -1, nullptr);
          break;
        case SegmentKind::kHold:
          emit(f, a1, r1, nullptr, door, palmMayTouch, -1, nullptr);
          break;
        case SegmentKind::kArm: {
          // On the move that reaches the knob the palm may meet the knob and the panel it is on
          // before the move ends: that is the touch. So may the hand meet the object it then
          // closes on.
          mix(a0, a1, ease(u), between);
          emit(f, between, r1, nullptr, door, palmMayTouch || seg.opens_door || seg.reaches_object, -1, nullptr);
          if (seg.opens_door && k == seg.frames) {
            rep.touch_frame = f;
            touchGrip = pose.world[task.arm().end].translation - doorTask->knobPosition();  // a pulled door is held from here
            grip = touchGrip;
          }
          break;
        }
        case SegmentKind::kGrasp: {
          if (!holding) {
            holding = true;
            taken = 0.0f;
            updateBodyBoxes(task.world(), pose, cs);  // the pose of the last frame: where the hand closes
            carryFrom = grabTask->carriedOffset(cs);
          }
          curl = ease(u);
          taken = u;
          emit(f, a1, r1, nullptr, door, true, -1, nullptr);
          if (k == seg.frames) {
            taken = 1.0f;
            rep.touch_frame = f;
          }
          break;
        }
        case SegmentKind::kDoor: {
          if (pulled) {
            // Let go of, the door swings on from where it was held, past the arm hanging.
            if (k == 1) doorFrom = door;
            door = doorFrom + (openAngle - doorFrom) * ease(u);
            doorOpen = true;
            emit(f, hangingOf(a1), r1, nullptr, door, false, -1, nullptr);  // every body box an obstacle, as the release checked
            if (k == seg.frames) rep.door_open_frame = f;
            break;
          }
          door = openAngle * ease(u);
          doorOpen = true;
          emit(f, a1, r1, nullptr, door, true, -1, nullptr);
          if (k == seg.frames) rep.door_open_frame = f;
          break;
        }
        case SegmentKind::kWalk: {
          // Two half steps: the lead foot swings while the other stands, then they swap. Pulling a
          // door back (held), the feet step back first and the body follows, pulling: the door
          // comes on as the feet clear its way.
          const bool pulling = pulled && hold > 0.0f && d < 0.0f;
          // The foot the route's position gives leads (they alternate along it), as the task checked.
          const StepFrame sf = stepFrame(r0, d, feetStart, task.leadFoot(r0), u, o.pelvis_drop_m, o.step_height_m, pulling);
          const glm::vec3 root = sf.root;
          const glm::vec3* targets = sf.feet;
          const int stance = sf.stance;
          const glm::vec3 plant = targets[stance];
          // A step may bring the palm to the knob (the door opens at its end) or the hand to the
          // object: the hand may meet it on the way, as on an arm move.
          emit(f, a1, root, targets, door, palmMayTouch || seg.opens_door || seg.reaches_object, stance, &plant);
          if (seg.opens_door && k == seg.frames) {
            rep.touch_frame = f;
            touchGrip = pose.world[task.arm().end].translation - doorTask->knobPosition();  // a pulled door is held from here
            grip = touchGrip;
          }
          break;
        }
      }
    }
    if (seg.kind == SegmentKind::kWalk) {
      feet[0] = feetStart[0] + glm::vec3(0, 0, d);
      feet[1] = feetStart[1] + glm::vec3(0, 0, d);
    }
  }
  if (report) *report = rep;
  return buildClip(skel, std::move(clip));
}

}  // namespace kine::learn
