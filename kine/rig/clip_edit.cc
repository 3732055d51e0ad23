#include "kine/rig/clip_edit.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "kine/rig/biped_names.h"
#include "kine/fk.h"
#include "kine/rig/rig_names.h"

namespace kine {

namespace {

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// An empty raw clip shaped like `c` (same joints, tracks and hinges) with `frames` frames.
RawClip shapedLike(const MotionClip& c, int frames, float frameTime) {
  RawClip r = c.raw();
  r.frames = frames;
  r.frame_time = frameTime;
  r.rotations.assign(static_cast<std::size_t>(frames) * r.joint_count, glm::quat(1, 0, 0, 0));
  r.translations.assign(static_cast<std::size_t>(frames) * r.track_count, glm::vec3(0.0f));
  r.hinge_angles.assign(static_cast<std::size_t>(frames) * r.hinge_count, 0.0f);
  r.mover_offsets.assign(static_cast<std::size_t>(frames) * r.mover_count, glm::vec3(0.0f));
  return r;
}

// Frame `out_frame` of `out` := the source at fractional frame `x` (clamped to the clip).
void sampleInto(const MotionClip& c, double x, RawClip& out, int outFrame) {
  const int last = c.frameCount() - 1;
  x = std::clamp(x, 0.0, static_cast<double>(last));
  int f0 = std::min(static_cast<int>(std::floor(x)), last);
  double u = x - f0;
  // Within a millionth of a frame of a key, take the key exactly.
  if (u > 1.0 - 1e-6 && f0 < last) {
    ++f0;
    u = 0.0;
  }
  if (u < 1e-6) u = 0.0;
  const int f1 = std::min(f0 + 1, last);
  const float uf = static_cast<float>(u);
  const RawClip& r = c.raw();
  for (int j = 0; j < r.joint_count; ++j) {
    out.rotation(outFrame, j) = u == 0.0 ? r.rotation(f0, j) : glm::normalize(glm::slerp(r.rotation(f0, j), r.rotation(f1, j), uf));
    if (r.hasTranslation(j)) out.translation(outFrame, j) = glm::mix(r.translation(f0, j), r.translation(f1, j), uf);
  }
  for (int h = 0; h < r.hinge_count; ++h) out.hinge(outFrame, h) = r.hinge(f0, h) + (r.hinge(f1, h) - r.hinge(f0, h)) * uf;
  for (int m = 0; m < r.mover_count; ++m) out.mover(outFrame, m) = glm::mix(r.mover(f0, m), r.mover(f1, m), uf);
}

glm::mat3 reflection(const glm::vec3& n) { return glm::mat3(1.0f) - 2.0f * glm::outerProduct(n, n); }

glm::quat reflected(const glm::mat3& m, const glm::quat& q) { return glm::normalize(glm::quat_cast(m * glm::mat3_cast(q) * m)); }

Side otherSide(Side s) { return s == Side::kLeft ? Side::kRight : s == Side::kRight ? Side::kLeft : s; }

}  // namespace

RawSkeleton describeSkeleton(const Skeleton& s) {
  RawSkeleton raw;
  for (int j = 0; j < s.jointCount(); ++j) {
    RawJoint rj;
    rj.name = s.name(j);
    rj.parent = s.parent(j);
    rj.offset = s.restOffset(j);
    rj.rest_rotation = s.restRotation(j);
    for (const Dof& d : s.dofs(j)) {
      rj.dofs.push_back({d.name, d.axis, static_cast<float>(d.min_radians * 180.0 / std::numbers::pi),
                         static_cast<float>(d.max_radians * 180.0 / std::numbers::pi)});
    }
    rj.box = s.box(j);
    raw.joints.push_back(std::move(rj));
  }
  return raw;
}

MotionClip resampleClip(const Skeleton& s, const MotionClip& c, double fps) {
  if (!std::isfinite(fps) || fps <= 0.0 || fps > 10000.0) {
    throw std::invalid_argument("--fps: expected frames per second in (0, 10000], got " + text(fps));
  }
  const double duration = static_cast<double>(c.frameCount() - 1) * c.frameTime();
  const int frames = static_cast<int>(std::llround(duration * fps)) + 1;
  if (frames > 10'000'000) throw std::invalid_argument("--fps: expected at most 10,000,000 frames, got " + std::to_string(frames));
  RawClip out = shapedLike(c, frames, static_cast<float>(1.0 / fps));
  for (int f = 0; f < frames; ++f) {
    const double t = f == frames - 1 ? duration : f / fps;
    sampleInto(c, t / c.frameTime(), out, f);
  }
  return buildClip(s, std::move(out));
}

MotionClip trimClip(const Skeleton& s, const MotionClip& c, double from, double to) {
  const double dt = c.frameTime(), duration = static_cast<double>(c.frameCount() - 1) * dt;
  const std::string range = "the clip's 0 to " + text(duration) + " s (frames 0 to " + std::to_string(c.frameCount() - 1) + ")";
  if (!std::isfinite(from) || from < 0.0) throw std::invalid_argument("--from: expected a time within " + range + ", got " + text(from) + " s");
  if (!std::isfinite(to) || to > duration + 1e-3 * dt) {
    throw std::invalid_argument("--to: expected a time within " + range + ", got " + text(to) + " s");
  }
  if (from > duration + 1e-3 * dt) throw std::invalid_argument("--from: expected a time within " + range + ", got " + text(from) + " s");
  if (from > to) throw std::invalid_argument("--from: expected a time before --to (" + text(to) + " s), got " + text(from) + " s");
  to = std::min(to, duration);
  const int frames = static_cast<int>(std::floor((to - from) / dt + 1e-3)) + 1;
  // A last frame at `to` when the span is not a whole number of frames.
  const bool tail = (to - from) - (frames - 1) * dt > 1e-3 * dt;
  RawClip out = shapedLike(c, frames + (tail ? 1 : 0), c.frameTime());
  for (int f = 0; f < frames; ++f) sampleInto(c, from / dt + f, out, f);
  if (tail) sampleInto(c, to / dt, out, frames);
  return buildClip(s, std::move(out));
}

Motion scaleMotion(const Skeleton& s, const MotionClip& c, double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) throw std::invalid_argument("units: expected a scale factor > 0, got " + text(factor));
  const float k = static_cast<float>(factor);
  RawSkeleton raw = describeSkeleton(s);
  for (RawJoint& j : raw.joints) {
    j.offset *= k;
    if (j.box) {
      j.box->center *= k;
      j.box->half_extents *= k;
    }
  }
  Skeleton scaled = buildSkeleton(raw);
  RawClip r = c.raw();
  for (glm::vec3& t : r.translations) t *= k;
  MotionClip clip = buildClip(scaled, std::move(r));
  return {std::move(scaled), std::move(clip)};
}

MotionClip removeRootMotion(const Skeleton& s, const MotionClip& c, int joint) {
  if (joint < 0 || joint >= s.jointCount()) throw std::invalid_argument("in place: expected a joint index, got " + std::to_string(joint));
  if (!c.hasTranslation(joint)) return c;
  RawClip r = c.raw();
  Pose pose(s);
  glm::vec3 start(0.0f);
  for (int f = 0; f < c.frameCount(); ++f) {
    poseAtFrame(s, c, f, pose);
    const glm::vec3 p = pose.world[joint].translation;
    if (f == 0) start = p;
    const glm::vec3 target(start.x, p.y, start.z);
    const int parent = s.parent(joint);
    const Transform up = parent < 0 ? Transform{} : pose.world[parent];
    r.translation(f, joint) = glm::inverse(up.rotation) * (target - up.translation);
  }
  return buildClip(s, std::move(r));
}

std::vector<int> mirrorPartners(const Skeleton& s, const RoleMap& roles) {
  const int n = s.jointCount();
  std::vector<int> partner(n);
  for (int j = 0; j < n; ++j) {
    partner[j] = j;
    const auto& key = roles.role_of_joint[j];
    if (key && key->side != Side::kCenter) {
      const int other = roles.joint({key->role, otherSide(key->side), key->index});
      if (other >= 0) {
        partner[j] = other;
        continue;
      }
    }
    const int parent = s.parent(j);
    if (parent >= 0 && partner[parent] != parent) {
      const std::vector<int> mine = s.children(parent), theirs = s.children(partner[parent]);
      if (mine.size() == theirs.size()) {
        partner[j] = theirs[std::find(mine.begin(), mine.end(), j) - mine.begin()];
      }
    }
  }
  // Only pairs: a joint whose partner does not pair back stays itself.
  for (int j = 0; j < n; ++j) {
    if (partner[partner[j]] != j) partner[j] = j;
  }
  return partner;
}

MotionClip mirrorClip(const Skeleton& s, const RoleMap& roles, const MotionClip& c) {
  const int n = s.jointCount();
  const std::vector<int> partner = mirrorPartners(s, roles);
  const Pose rest(s);
  // The sagittal plane at rest.
  glm::vec3 normal(1.0f, 0.0f, 0.0f);
  for (Role side : {Role::kThigh, Role::kUpperArm, Role::kClavicle}) {
    const int l = roles.joint(side, Side::kLeft), r = roles.joint(side, Side::kRight);
    if (l < 0 || r < 0) continue;
    glm::vec3 d = rest.world[l].translation - rest.world[r].translation;
    d.y = 0.0f;
    if (glm::length(d) > 1e-6f) {
      normal = glm::normalize(d);
      break;
    }
  }
  const int hips = roles.joint(Role::kHips);
  const glm::vec3 centre = rest.world[hips >= 0 ? hips : 0].translation;
  const glm::mat3 m = reflection(normal);
  auto mirrorPoint = [&](const glm::vec3& p) { return centre + m * (p - centre); };

  RawClip r = c.raw();
  Pose pose(s);
  std::vector<Transform> world(n);
  for (int f = 0; f < c.frameCount(); ++f) {
    poseAtFrame(s, c, f, pose);
    for (int j = 0; j < n; ++j) {
      const int p = partner[j];
      const glm::quat delta = pose.world[p].rotation * glm::inverse(rest.world[p].rotation);
      const glm::quat rotation = glm::normalize(reflected(m, delta) * rest.world[j].rotation);
      const int parent = s.parent(j);
      const Transform up = parent < 0 ? Transform{} : world[parent];
      r.rotation(f, j) = glm::normalize(glm::inverse(up.rotation) * rotation);
      glm::vec3 local = c.translation(f, j);
      if (c.hasTranslation(j)) {
        local = glm::inverse(up.rotation) * (mirrorPoint(pose.world[p].translation) - up.translation);
        r.translation(f, j) = local;
      }
      world[j] = {rotation, up.translation + up.rotation * local};
    }
  }
  return buildClip(s, std::move(r));
}

NameProfile parseNameProfile(const std::string& name) {
  if (name == "keep") return NameProfile::kKeep;
  if (name == "biped") return NameProfile::kBiped;
  if (name == "cs") return NameProfile::kCharacterStudio;
  if (name == "mixamo") return NameProfile::kMixamo;
  throw std::invalid_argument("--names: expected keep, biped, cs or mixamo, got '" + name + "'");
}

Skeleton renameByRole(const Skeleton& s, const RoleMap& roles, NameProfile profile) {
  if (profile == NameProfile::kKeep) return s;
  if (profile == NameProfile::kCharacterStudio) requireBodyRoles(s, roles);
  RawSkeleton raw = describeSkeleton(s);
  std::vector<std::string> names(s.jointCount());
  std::vector<bool> renamed(s.jointCount(), false);
  for (int j = 0; j < s.jointCount(); ++j) {
    names[j] = s.name(j);
    const auto& key = roles.role_of_joint[j];
    const BipedPart* part = key ? bipedPartFor(*key) : nullptr;
    const std::string mixamo = key && profile == NameProfile::kMixamo ? mixamoJointName(*key) : std::string();
    if (profile == NameProfile::kMixamo) {
      if (mixamo.empty()) continue;
      names[j] = mixamo;
    } else if (part && profile == NameProfile::kBiped) names[j] = bipedJointName("Bip01", *part);
    else if (part && !part->cs_word.empty()) names[j] = std::string(part->cs_word);
    else if (j == 0 && profile == NameProfile::kBiped) names[j] = "Bip01";
    else continue;
    renamed[j] = true;
  }
  // Renamed joints win their names; the others give way with _2, _3.
  auto taken = [&](const std::string& name, int self) {
    for (int k = 0; k < s.jointCount(); ++k) {
      if (k != self && names[k] == name && (renamed[k] || k < self)) return true;
    }
    return false;
  };
  for (int j = 0; j < s.jointCount(); ++j) {
    if (renamed[j] || !taken(names[j], j)) continue;
    int suffix = 2;
    while (taken(s.name(j) + "_" + std::to_string(suffix), j)) ++suffix;
    names[j] = s.name(j) + "_" + std::to_string(suffix);
  }
  for (int j = 0; j < s.jointCount(); ++j) raw.joints[j].name = names[j];
  return buildSkeleton(raw);
}

Motion turnWorld(const Skeleton& s, const MotionClip& c, const glm::quat& turnIn) {
  const glm::quat turn = glm::normalize(turnIn);
  const glm::quat back = glm::inverse(turn);
  const glm::mat3 m = glm::mat3_cast(turn);
  RawSkeleton raw = describeSkeleton(s);
  for (RawJoint& j : raw.joints) {
    j.offset = turn * j.offset;
    j.rest_rotation = glm::normalize(turn * j.rest_rotation * back);
    for (RawDof& d : j.dofs) d.axis = glm::normalize(turn * d.axis);
    if (j.box) {
      j.box->center = turn * j.box->center;
      j.box->axes = m * j.box->axes;
    }
  }
  Skeleton turned = buildSkeleton(raw);
  RawClip r = c.raw();
  for (glm::quat& q : r.rotations) q = glm::normalize(turn * q * back);
  for (glm::vec3& t : r.translations) t = turn * t;
  MotionClip clip = buildClip(turned, std::move(r));
  return {std::move(turned), std::move(clip)};
}

MotionClip placeClip(const Skeleton& s, const MotionClip& c, const glm::quat& turnIn, const glm::vec3& position) {
  const glm::quat turn = glm::normalize(turnIn);
  RawClip r = c.raw();
  if (!r.hasTranslation(0)) r.addTranslationTrack(0, s.restOffset(0));
  for (int f = 0; f < r.frames; ++f) {
    r.rotation(f, 0) = glm::normalize(turn * r.rotation(f, 0));
    r.translation(f, 0) = turn * r.translation(f, 0) + position;
    for (int m = 0; m < r.mover_count; ++m) r.mover(f, m) = turn * r.mover(f, m);
  }
  return buildClip(s, std::move(r));
}

glm::quat yUpToZUp() { return glm::angleAxis(static_cast<float>(std::numbers::pi / 2), glm::vec3(1.0f, 0.0f, 0.0f)); }

Motion restFromTime(const Skeleton& s, const MotionClip& c, double time) {
  const double dt = c.frameTime(), duration = static_cast<double>(c.frameCount() - 1) * dt;
  if (!std::isfinite(time) || time < 0.0 || time > duration + 1e-3 * dt) {
    throw std::invalid_argument("--rest-from: expected a time within the clip's 0 to " + text(duration) + " s (frames 0 to " +
                                std::to_string(c.frameCount() - 1) + "), got " + text(time) + " s");
  }
  // The pose at `time`, sampled as trimClip samples.
  RawClip one = shapedLike(c, 1, c.frameTime());
  sampleInto(c, std::min(time, duration) / dt, one, 0);
  Pose pose(s);
  for (int j = 0; j < s.jointCount(); ++j) {
    pose.local_rotations[j] = one.rotation(0, j);
    pose.local_translations[j] = one.hasTranslation(j) ? one.translation(0, j) : s.restOffset(j);
  }
  forwardKinematics(s, pose);
  const int n = s.jointCount();
  auto parentWorld = [&](int j) { return s.parent(j) < 0 ? glm::quat(1, 0, 0, 0) : pose.world[s.parent(j)].rotation; };

  RawSkeleton raw = describeSkeleton(s);
  for (int j = 0; j < n; ++j) {
    RawJoint& rj = raw.joints[j];
    const int p = s.parent(j);
    rj.offset = p < 0 ? pose.world[j].translation : pose.world[j].translation - pose.world[p].translation;
    rj.rest_rotation = glm::quat(1, 0, 0, 0);
    rj.dofs.clear();
    if (rj.box) {
      const glm::quat w = pose.world[j].rotation;
      rj.box->center = w * rj.box->center;
      rj.box->axes = glm::mat3_cast(w) * rj.box->axes;
    }
  }
  Skeleton rested = buildSkeleton(raw);
  RawClip r = c.raw();
  for (int f = 0; f < r.frames; ++f) {
    for (int j = 0; j < n; ++j) {
      const glm::quat up = parentWorld(j);
      r.rotation(f, j) = glm::normalize(up * r.rotation(f, j) * glm::inverse(pose.world[j].rotation));
      if (r.hasTranslation(j)) r.translation(f, j) = up * r.translation(f, j);
    }
  }
  MotionClip clip = buildClip(rested, std::move(r));
  return {std::move(rested), std::move(clip)};
}

Motion addRootAbove(const Skeleton& s, const MotionClip& c, const std::string& name) {
  RawSkeleton raw = describeSkeleton(s);
  for (RawJoint& j : raw.joints) j.parent += 1;
  RawJoint root;
  root.name = name;
  raw.joints.insert(raw.joints.begin(), root);
  raw.joints[1].parent = 0;
  Skeleton grown = buildSkeleton(raw);
  const RawClip& src = c.raw();
  RawClip r = src;
  r.joint_count = src.joint_count + 1;
  r.rotations.clear();
  r.rotations.reserve(static_cast<std::size_t>(src.frames) * r.joint_count);
  for (int f = 0; f < src.frames; ++f) {
    r.rotations.push_back(glm::quat(1, 0, 0, 0));
    for (int j = 0; j < src.joint_count; ++j) r.rotations.push_back(src.rotation(f, j));
  }
  r.track_of_joint.insert(r.track_of_joint.begin(), -1);
  MotionClip clip = buildClip(grown, std::move(r));
  return {std::move(grown), std::move(clip)};
}

Motion addEndSites(const Skeleton& s, const MotionClip& c) {
  RawSkeleton raw = describeSkeleton(s);
  std::vector<int> added;  // the leaf each new joint ends
  for (int j = 0; j < s.jointCount(); ++j) {
    const std::string& n = s.name(j);
    if (!s.children(j).empty() || (n.size() >= 4 && n.compare(n.size() - 4, 4, "_End") == 0)) continue;
    RawJoint end;
    end.name = n + "_End";
    while (s.find(end.name) >= 0) end.name += "_";
    end.parent = j;
    const glm::vec3 bone = s.restOffset(j);
    end.offset = glm::length(bone) > 1e-6f ? glm::inverse(s.restRotation(j)) * (0.25f * bone) : glm::vec3(0, 0.01f, 0);
    raw.joints.push_back(end);
    added.push_back(j);
  }
  if (added.empty()) return {s, c};
  Skeleton grown = buildSkeleton(raw);
  const RawClip& src = c.raw();
  RawClip r = src;
  r.joint_count = grown.jointCount();
  r.rotations.clear();
  for (int f = 0; f < src.frames; ++f) {
    for (int j = 0; j < src.joint_count; ++j) r.rotations.push_back(src.rotation(f, j));
    for (std::size_t k = 0; k < added.size(); ++k) r.rotations.push_back(glm::quat(1, 0, 0, 0));
  }
  r.track_of_joint.resize(grown.jointCount(), -1);
  MotionClip clip = buildClip(grown, std::move(r));
  return {std::move(grown), std::move(clip)};
}

Skeleton withBoneBoxes(const Skeleton& s) {
  for (int j = 0; j < s.jointCount(); ++j) {
    if (s.box(j)) return s;
  }
  const Pose rest(s);
  glm::vec3 lo(rest.world[0].translation), hi(lo);
  for (const Transform& t : rest.world) {
    lo = glm::min(lo, t.translation);
    hi = glm::max(hi, t.translation);
  }
  const float minWidth = 0.005f * std::max(glm::length(hi - lo), 1e-3f);
  RawSkeleton raw = describeSkeleton(s);
  for (int j = 0; j < s.jointCount(); ++j) {
    const std::vector<int> kids = s.children(j);
    if (kids.empty()) continue;
    glm::vec3 toward(0.0f);
    for (int k : kids) toward += s.restOffset(k);
    toward /= static_cast<float>(kids.size());
    const float length = glm::length(toward);
    if (length < 1e-6f) continue;
    const glm::vec3 x = toward / length;
    const glm::vec3 helper = std::fabs(x.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 z = glm::normalize(glm::cross(x, helper));
    const glm::vec3 y = glm::cross(z, x);
    const float half = std::max(0.075f * length, 0.5f * minWidth);
    raw.joints[j].box = Obb{toward * 0.5f, glm::mat3(x, y, z), glm::vec3(0.5f * length, half, half)};
  }
  return buildSkeleton(raw);
}

}  // namespace kine
