#include "learn/bake.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kine/ik.h"
#include "kine/rig/biped_names.h"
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

namespace {

// 1. The timeline: a segment per action, and what the event adds after it (the door swinging
// open; a pulled door let go of, swinging, and the arm back), with still frames at both ends.
std::vector<Segment> timeline(const Task& task, const RecordedAction& rec, const BakeOptions& o) {
  const std::vector<RecordedPose>& poses = rec.poses;
  std::vector<Segment> segments;
  const int holdFrames = static_cast<int>(std::lround(o.hold_seconds * o.fps));
  const int last = static_cast<int>(poses.size()) - 1;
  if (holdFrames > 0) segments.push_back({SegmentKind::kHold, 0, 0, holdFrames, false});
  for (std::size_t k = 0; k < rec.actions.size(); ++k) {
    const TaskAction& a = task.action(rec.actions[k]);
    const Dimension& dim = task.space().dimension(a.dimension);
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
    seg.opens_door = task.eventOnTouch() && poses[k + 1].event && !poses[k].event;
    segments.push_back(seg);
    if (task.eventHeld()) {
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
  return segments;
}

int frameCount(const std::vector<Segment>& segments) {
  int frames = 1;
  for (const Segment& s : segments) frames += s.frames;
  return frames;
}

// 2. The frames: one bake's mutable state, a frame at a time. Feet: world ankle targets; the
// stance foot stays where it was planted.
class Baker {
 public:
  Baker(const Task& task, const RecordedAction& rec, const BakeOptions& o, int frames)
      : task_(task),
        rec_(rec),
        o_(o),
        skel_(task.skeleton()),
        pulled_(task.eventHeld()),
        moves_object_(task.movedObject() >= 0),
        event_hinge_(task.eventHinge()),
        hinges_(static_cast<int>(task.world().scene().hinges.size())),
        movers_(static_cast<int>(task.world().scene().movers.size())),
        open_angle_(task.eventHingeRadians()),
        legs_{legChain(skel_, Side::kLeft, task.options().root_name), legChain(skel_, Side::kRight, task.options().root_name)},
        clip_(makeRestClip(skel_, frames, 1.0f / o.fps, hinges_, movers_)),
        pose_(skel_),
        cs_(task.world()) {
    rep_.frames = frames;
    rep_.duration_seconds = static_cast<float>(frames - 1) * (1.0f / o.fps);
    place(rec.poses.front().joints, rec.poses.front().root);
    forwardKinematics(skel_, pose_);
    feet_[0] = pose_.world[legs_[0].end].translation;
    feet_[1] = pose_.world[legs_[1].end].translation;
    cs_.body_body = false;
    // Grab: the fingers that curl when the hand closes.
    if (moves_object_) {
      for (int j = 0; j < skel_.jointCount(); ++j) {
        bool below = false;
        for (int p = skel_.parent(j); p >= 0 && !below; p = skel_.parent(p)) below = p == task.arm().end;
        if (!below || skel_.dofs(j).size() != 1 || skel_.dofs(j)[0].name != "flexion") continue;
        fingers_.push_back(j);
      }
    }
    // The joints with the acting arm hanging (a pulled door let go of).
    task.armAngles(-1, hang_upper_, hang_middle_, hang_hand_);
  }

  void run(const std::vector<Segment>& segments) {
    emit(0, rec_.poses.front().joints, rec_.poses.front().root, nullptr, 0.0f, false, -1, nullptr);
    for (const Segment& seg : segments) play(seg);
  }
  BakeReport report() const { return rep_; }
  RawClip takeClip() { return std::move(clip_); }

 private:
  // A recorded pose: the task's base pose (the other arm hanging), the fixed joints, the moved
  // joints and the root.
  void place(const Joints& joints, const glm::vec3& root) {
    task_.poseFor(-1, pose_);
    for (const Joints* list : {&rec_.fixed, &joints}) {
      for (const JointAngles& j : *list) pose_.local_rotations[j.joint] = dofRotation(skel_, j.joint, std::span<const float>(j.radians, j.count));
    }
    pose_.local_translations[0] = root;
  }

  const Joints& hangingOf(const Joints& joints) {
    hanging_ = joints;
    for (JointAngles& j : hanging_) {
      const float* from = j.joint == task_.arm().upper    ? hang_upper_
                          : j.joint == task_.arm().middle ? &hang_middle_
                          : j.joint == task_.arm().end    ? hang_hand_
                                                          : nullptr;
      if (from) std::copy(from, from + j.count, j.radians);
    }
    return hanging_;
  }

  void emit(int f, const Joints& joints, glm::vec3 root, const glm::vec3* footTargets, float doorAngle, bool palmMayTouch, int plantedFoot,
            const glm::vec3* plant) {
    // The recorded (interpolated) joints and root.
    place(joints, root);
    for (int j : fingers_) {
      const float a = curl_ * std::min(skel_.dofs(j)[0].max_radians, 50.0f * kPi / 180.0f);
      pose_.local_rotations[j] = dofRotation(skel_, j, std::span<const float>(&a, 1));
    }
    forwardKinematics(skel_, pose_);
    if (footTargets) placeFeet(skel_, pose_, legs_, footTargets);
    if (pulled_ && hold_ > 0.0f) {
      // The hand on the knob (two-bone IK), the door where it holds it; blended with the
      // recorded arm while the hand takes hold or lets go.
      const float angle = task_.holdFrame(pose_, cs_, grip_, hold_, held_angle_, hold_angle_);
      held_angle_ = angle;
      doorAngle = angle;
      palmMayTouch = true;
    }
    for (int j = 0; j < skel_.jointCount(); ++j) clip_.rotation(f, j) = pose_.local_rotations[j];
    clip_.translation(f, 0) = pose_.local_translations[0];
    for (int h = 0; h < hinges_; ++h) clip_.hinge(f, h) = h == event_hinge_ ? doorAngle : 0.0f;
    if (plant && plantedFoot >= 0) {
      rep_.max_foot_slide_m = std::max(rep_.max_foot_slide_m, glm::distance(pose_.world[legs_[plantedFoot].end].translation, *plant));
    }
    // The object: where it stands, sliding into the closing hand, then carried.
    glm::vec3 offset(0.0f);
    if (moves_object_) {
      updateBodyBoxes(task_.world(), pose_, cs_);
      offset = !holding_ ? glm::vec3(0.0f) : taken_ < 1.0f ? carry_from_ * ease(taken_) : task_.carriedOffset(cs_);
      for (int m = 0; m < movers_; ++m) clip_.mover(f, m) = offset;
    }
    if (rep_.first_collision_frame < 0) {
      // Collisions at this frame.
      if (event_hinge_ >= 0) cs_.hinge_angles[event_hinge_] = doorAngle;
      if (!moves_object_) updateBodyBoxes(task_.world(), pose_, cs_);
      std::string what;
      if (task_.bakedFrameCollides(cs_, {palmMayTouch, holding_ || hold_ > 0.0f}, offset, what)) {
        rep_.first_collision_frame = f;
        rep_.first_collision = what;
      }
    }
  }

  // The touch at the end of a move: the frame, and (a pulled door) where the wrist holds the knob from.
  void touch(int f) {
    rep_.touch_frame = f;
    touch_grip_ = pose_.world[task_.arm().end].translation - task_.heldPoint();  // a pulled door is held from here
    grip_ = touch_grip_;
  }

  void play(const Segment& seg) {
    const RecordedPose& p0 = rec_.poses[seg.from];
    const RecordedPose& p1 = rec_.poses[seg.to];
    // A pulled door: the hand holds the knob over the moves from a held pose (and at the end of
    // the clip while the last pose is held); it lets go in the kLetGo segment after.
    const bool heldBefore = pulled_ && p0.held && seg.from != seg.to;
    const bool heldStill = pulled_ && seg.kind == SegmentKind::kHold && p1.held;
    const bool takesHold = heldBefore && (seg.from == 0 || !rec_.poses[seg.from - 1].held);
    const glm::vec3 feetStart[2] = {feet_[0], feet_[1]};
    for (int k = 1; k <= seg.frames; ++k, ++f_) {
      const float u = static_cast<float>(k) / static_cast<float>(seg.frames);
      const bool palmMayTouch = door_open_ ? door_ < open_angle_ : false;
      if (pulled_ && seg.kind != SegmentKind::kLetGo) {
        // The hand holds the knob from the touch until it lets go. The wrist holds it where the
        // touch left it, moving to the task's grip over the first held move.
        hold_ = heldBefore || heldStill ? 1.0f : 0.0f;
        if (takesHold) {
          grip_ = touch_grip_ + (task_.heldGrip() - touch_grip_) * ease(u);
        } else if (heldBefore) {
          grip_ = task_.heldGrip();
        }
        hold_angle_ = -1.0f;
      }
      frame(seg, k, u, palmMayTouch, p0, p1, feetStart);
    }
    if (seg.kind == SegmentKind::kWalk) {
      const float d = p1.root.z - p0.root.z;
      feet_[0] = feetStart[0] + glm::vec3(0, 0, d);
      feet_[1] = feetStart[1] + glm::vec3(0, 0, d);
    }
  }

  // Frame k (of seg.frames, at u = k / frames) of a segment.
  void frame(const Segment& seg, int k, float u, bool palmMayTouch, const RecordedPose& p0, const RecordedPose& p1,
             const glm::vec3 (&feetStart)[2]) {
    const Joints& a1 = p1.joints;
    const glm::vec3 r1 = p1.root;
    const int f = f_;
    switch (seg.kind) {
      case SegmentKind::kLetGo:
        // The hand lets go of the knob where it held it and drops; the door waits.
        if (k == 1) rep_.release_frame = f - 1;
        hold_ = 1.0f - ease(u);
        hold_angle_ = held_angle_;
        mix(a1, hangingOf(a1), ease(u), between_);
        emit(f, between_, r1, nullptr, held_angle_, true, -1, nullptr);
        if (k == seg.frames) {
          hold_ = 0.0f;
          door_ = held_angle_;
        }
        break;
      case SegmentKind::kArmBack:
        // The door open, the arm takes the pose the state records.
        mix(hangingOf(a1), a1, ease(u), between_);
        emit(f, between_, r1, nullptr, door_, false, -1, nullptr);
        break;
      case SegmentKind::kHold:
        emit(f, a1, r1, nullptr, door_, palmMayTouch, -1, nullptr);
        break;
      case SegmentKind::kArm:
        // On the move that reaches the knob the palm may meet the knob and the panel it is on
        // before the move ends: that is the touch. So may the hand meet the object it then
        // closes on.
        mix(p0.joints, a1, ease(u), between_);
        emit(f, between_, r1, nullptr, door_, palmMayTouch || seg.opens_door || seg.reaches_object, -1, nullptr);
        if (seg.opens_door && k == seg.frames) touch(f);
        break;
      case SegmentKind::kGrasp:
        grasp(seg, k, u, a1, r1);
        break;
      case SegmentKind::kDoor:
        swing(seg, k, u, a1, r1);
        break;
      case SegmentKind::kWalk:
        walk(seg, k, u, palmMayTouch, p0, a1, feetStart);
        break;
    }
  }

  void grasp(const Segment& seg, int k, float u, const Joints& a1, const glm::vec3& r1) {
    if (!holding_) {
      holding_ = true;
      taken_ = 0.0f;
      updateBodyBoxes(task_.world(), pose_, cs_);  // the pose of the last frame: where the hand closes
      carry_from_ = task_.carriedOffset(cs_);
    }
    curl_ = ease(u);
    taken_ = u;
    emit(f_, a1, r1, nullptr, door_, true, -1, nullptr);
    if (k == seg.frames) {
      taken_ = 1.0f;
      rep_.touch_frame = f_;
    }
  }

  void swing(const Segment& seg, int k, float u, const Joints& a1, const glm::vec3& r1) {
    if (pulled_) {
      // Let go of, the door swings on from where it was held, past the arm hanging.
      if (k == 1) door_from_ = door_;
      door_ = door_from_ + (open_angle_ - door_from_) * ease(u);
      door_open_ = true;
      emit(f_, hangingOf(a1), r1, nullptr, door_, false, -1, nullptr);  // every body box an obstacle, as the release checked
      if (k == seg.frames) rep_.door_open_frame = f_;
      return;
    }
    door_ = open_angle_ * ease(u);
    door_open_ = true;
    emit(f_, a1, r1, nullptr, door_, true, -1, nullptr);
    if (k == seg.frames) rep_.door_open_frame = f_;
  }

  void walk(const Segment& seg, int k, float u, bool palmMayTouch, const RecordedPose& p0, const Joints& a1, const glm::vec3 (&feetStart)[2]) {
    // Two half steps: the lead foot swings while the other stands, then they swap. Pulling a
    // door back (held), the feet step back first and the body follows, pulling: the door
    // comes on as the feet clear its way.
    const glm::vec3 r0 = p0.root;
    const float d = rec_.poses[seg.to].root.z - r0.z;
    const bool pulling = pulled_ && hold_ > 0.0f && d < 0.0f;
    // The foot the route's position gives leads (they alternate along it), as the task checked.
    const StepFrame sf = stepFrame(r0, d, feetStart, task_.leadFoot(r0), u, o_.pelvis_drop_m, o_.step_height_m, pulling);
    const glm::vec3 plant = sf.feet[sf.stance];
    // A step may bring the palm to the knob (the door opens at its end) or the hand to the
    // object: the hand may meet it on the way, as on an arm move.
    emit(f_, a1, sf.root, sf.feet, door_, palmMayTouch || seg.opens_door || seg.reaches_object, sf.stance, &plant);
    if (seg.opens_door && k == seg.frames) touch(f_);
  }

  const Task& task_;
  const RecordedAction& rec_;
  const BakeOptions& o_;
  const Skeleton& skel_;
  const bool pulled_, moves_object_;
  const int event_hinge_, hinges_, movers_;
  const float open_angle_;
  const TwoBoneChain legs_[2];
  RawClip clip_;
  BakeReport rep_;
  Pose pose_;
  CollisionState cs_;
  int f_ = 1;  // the frame being made
  glm::vec3 feet_[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
  float door_ = 0.0f, door_from_ = 0.0f;
  bool door_open_ = false;
  // Grab: the fingers that curl when the hand closes, how far they have (0 to 1), and how far
  // the object has slid into the hand (0 to 1; 1 and after: carried).
  std::vector<int> fingers_;
  float curl_ = 0.0f, taken_ = 0.0f;
  bool holding_ = false;
  glm::vec3 carry_from_{0.0f};  // the object's offset when the hand closed on it
  // A pulled door: how far the arm holds the knob (0 not, 1 fully; between, blending in or out),
  // the door's angle where the hand holds it (-1: where the hand has pulled it, from the pose),
  // and the last angle it was held at.
  float hold_ = 0.0f, hold_angle_ = -1.0f, held_angle_ = 0.0f;
  // Where the wrist holds the knob, from its centre with the door closed: where the touch left
  // it, moving over the first held move to the task's grip (where the learned states hold it).
  glm::vec3 grip_{0.0f}, touch_grip_{0.0f};
  float hang_upper_[3] = {0, 0, 0}, hang_middle_ = 0.0f, hang_hand_[3] = {0, 0, 0};
  Joints between_, hanging_;
};

}  // namespace

MotionClip bakeRecorded(const Task& task, const RecordedAction& rec, const BakeOptions& o, BakeReport* report) {
  validate(o);
  checkShape(task, rec);
  const std::vector<Segment> segments = timeline(task, rec, o);
  Baker baker(task, rec, o, frameCount(segments));
  baker.run(segments);
  if (report) *report = baker.report();
  return buildClip(task.skeleton(), baker.takeClip());
}

}  // namespace kine::learn
