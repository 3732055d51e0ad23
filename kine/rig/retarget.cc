#include "kine/rig/retarget.h"

#include "kine/rig/body_measure.h"

#include "kine/ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/gtc/quaternion.hpp>

namespace kine {

namespace {

// The joint a mapped joint's bone points to: the next role down the body.
RoleKey nextRole(const RoleKey& k, const RoleMap& roles) {
  switch (k.role) {
    case Role::kHips: return {Role::kSpine, Side::kCenter, 0};
    case Role::kSpine:
      return roles.joint({Role::kSpine, Side::kCenter, k.index + 1}) >= 0 ? RoleKey{Role::kSpine, Side::kCenter, k.index + 1}
                                                                              : RoleKey{Role::kNeck, Side::kCenter, 0};
    case Role::kNeck:
      return roles.joint({Role::kNeck, Side::kCenter, k.index + 1}) >= 0 ? RoleKey{Role::kNeck, Side::kCenter, k.index + 1}
                                                                             : RoleKey{Role::kHead, Side::kCenter, 0};
    case Role::kClavicle: return {Role::kUpperArm, k.side, 0};
    case Role::kUpperArm: return {Role::kForearm, k.side, 0};
    case Role::kForearm: return {Role::kHand, k.side, 0};
    case Role::kThigh: return {Role::kCalf, k.side, 0};
    case Role::kCalf: return {Role::kFoot, k.side, 0};
    case Role::kFoot: return {Role::kToe, k.side, 0};
    default: return k;  // head, hand, toe: no bone to align
  }
}

// The rotation taking unit vector a onto unit vector b by the shortest arc.
glm::quat between(const glm::vec3& a, const glm::vec3& b) {
  const float d = glm::dot(a, b);
  if (d > 1.0f - 1e-7f) return glm::quat(1, 0, 0, 0);
  if (d < -1.0f + 1e-7f) {
    glm::vec3 axis = glm::cross(a, glm::vec3(1, 0, 0));
    if (glm::length(axis) < 1e-3f) axis = glm::cross(a, glm::vec3(0, 1, 0));
    return glm::angleAxis(3.14159265358979f, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

// Where a standing rig faces at rest, on the ground plane: left x up, its left taken across
// the hips and the shoulders (the left thigh and upper arm less the right ones), so the roles'
// own sides say it whichever way the rig was built. Zero when the rest gives no left (the
// thighs and arms over one another).
glm::vec3 restFacing(const Skeleton& s, const RoleMap& roles, const Pose& rest) {
  glm::vec3 left(0.0f);
  for (const Role r : {Role::kThigh, Role::kUpperArm}) {
    const int l = roles.joint(r, Side::kLeft), rt = roles.joint(r, Side::kRight);
    if (l >= 0 && rt >= 0) left += rest.world[l].translation - rest.world[rt].translation;
  }
  left.y = 0.0f;
  const float size = legLength(s, roles);
  if (!(glm::length(left) > 0.05f * size)) return glm::vec3(0.0f);
  return glm::normalize(glm::cross(left, glm::vec3(0.0f, 1.0f, 0.0f)));
}

struct Interval {
  int first, last;
};

// Frames where the joint stays still (moves less than `still` between frames) and near the
// floor, as runs of at least two frames.
std::vector<Interval> stillIntervals(const std::vector<glm::vec3>& w, int n, int joint, int frames, float still, float floorY,
                                     float nearFloor) {
  std::vector<Interval> out;
  int start = -1;
  for (int f = 0; f < frames; ++f) {
    const glm::vec3 p = w[static_cast<std::size_t>(f) * n + joint];
    const bool low = p.y < floorY + nearFloor;
    const bool stillHere = low && ((f > 0 && glm::distance(p, w[static_cast<std::size_t>(f - 1) * n + joint]) < still) ||
                                   (f + 1 < frames && glm::distance(p, w[static_cast<std::size_t>(f + 1) * n + joint]) < still));
    if (stillHere && start < 0) start = f;
    if ((!stillHere || f + 1 == frames) && start >= 0) {
      const int last = stillHere ? f : f - 1;
      if (last > start) out.push_back({start, last});
      start = -1;
    }
  }
  return out;
}

// Weight of a contact at frame f: 1 inside, easing to 0 over `blend` frames outside.
float contactWeight(const Interval& c, int f, int blend) {
  if (f >= c.first && f <= c.last) return 1.0f;
  const int d = f < c.first ? c.first - f : f - c.last;
  if (d > blend) return 0.0f;
  const float u = 1.0f - static_cast<float>(d) / static_cast<float>(blend + 1);
  return u * u * (3.0f - 2.0f * u);
}

// `ws`: the source's world joint positions per frame; `floorY`: the lowest any of them comes.
void keepContacts(const Skeleton& src, const RoleMap& srcRoles, const std::vector<glm::vec3>& ws, float floorY, const Skeleton& trg,
                  const RoleMap& trgRoles, const ContactOptions& o, const MotionClip& transferred, RawClip& out, RetargetReport& rep) {
  struct Goal {
    TwoBoneChain chain;
    Interval when;
    glm::vec3 point;
    bool foot;
    std::vector<int> reach;  // joints that may turn to bring a hand within reach (clavicle, spine)
  };
  std::vector<Goal> goals;
  const int frames = transferred.frameCount();
  const std::vector<glm::vec3> wt = worldPositions(trg, transferred);
  const int ns = src.jointCount(), nt = trg.jointCount();
  auto chainOf = [&](const RoleMap& roles, Role a, Role b, Role c, Side side) {
    return TwoBoneChain{roles.joint(a, side), roles.joint(b, side), roles.joint(c, side)};
  };
  if (o.feet) {
    // Near the floor means within a tenth of the leg's length; still, slower than
    // still_legs_per_s leg lengths a second, as the clip's frames are timed.
    const float hips = legLength(src, srcRoles);
    const float stillPerFrame = o.still_legs_per_s * hips * transferred.frameTime();
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const int sf = srcRoles.joint(Role::kFoot, side);
      const TwoBoneChain leg = chainOf(trgRoles, Role::kThigh, Role::kCalf, Role::kFoot, side);
      for (const Interval& i : stillIntervals(ws, ns, sf, frames, stillPerFrame, floorY, 0.1f * hips)) {
        // Hold the target's foot where the transfer puts it in the middle of the stance (where
        // a still source's foot is all along; a skating one's, halfway through its skate).
        goals.push_back({leg, i, wt[static_cast<std::size_t>((i.first + i.last) / 2) * nt + leg.end], true, {}});
      }
    }
  }
  for (const HandContact& h : o.hands) {
    const TwoBoneChain arm = chainOf(trgRoles, Role::kUpperArm, Role::kForearm, Role::kHand, h.side);
    std::vector<int> reach;
    if (trgRoles.joint(Role::kClavicle, h.side) >= 0) reach.push_back(trgRoles.joint(Role::kClavicle, h.side));
    for (int k = trgRoles.chainLength(Role::kSpine) - 1; k >= 0; --k) {
      reach.push_back(trgRoles.joint(Role::kSpine, Side::kCenter, k));
    }
    goals.push_back({arm, {std::clamp(h.first_frame, 0, frames - 1), std::clamp(h.last_frame, 0, frames - 1)}, h.point, false, reach});
  }
  std::vector<ContactResult> results;
  for (const Goal& g : goals) {
    ContactResult r;
    r.foot = g.foot;
    r.side = trgRoles.role_of_joint[g.chain.end] ? trgRoles.role_of_joint[g.chain.end]->side : Side::kCenter;
    r.first_frame = g.when.first;
    r.last_frame = g.when.last;
    r.point = g.point;
    results.push_back(r);
  }
  Pose pose(trg);
  for (int f = 0; f < frames; ++f) {
    poseAtFrame(trg, transferred, f, pose);
    bool changed = false;
    for (const Goal& g : goals) {
      const float w = contactWeight(g.when, f, o.blend_frames);
      if (w <= 0.0f) continue;
      const glm::vec3 now = pose.world[g.chain.end].translation;
      // Inside the contact the end joint is on its point; outside, the correction made at the
      // contact's nearer end fades out, so a foot the transfer already plants keeps its swing
      // as the source moves it (pulling it toward the point would land it early).
      const int edge = std::clamp(f, g.when.first, g.when.last);
      const glm::vec3 correction = g.point - wt[static_cast<std::size_t>(edge) * nt + g.chain.end];
      const glm::vec3 target = (f >= g.when.first && f <= g.when.last) ? g.point : now + w * correction;
      // Out of the arm's reach: turn the clavicle and upper spine toward the target first
      // (cyclic coordinate descent, at most 15 degrees a joint a pass).
      const float reachLength = glm::length(trg.restOffset(g.chain.middle)) + glm::length(trg.restOffset(g.chain.end));
      for (int pass = 0; pass < 8 && glm::distance(pose.world[g.chain.upper].translation, target) > 0.97f * reachLength; ++pass) {
        for (int j : g.reach) {
          const glm::vec3 pj = pose.world[j].translation;
          const glm::vec3 v1 = pose.world[g.chain.end].translation - pj, v2 = target - pj;
          if (glm::length(v1) < 1e-6f || glm::length(v2) < 1e-6f) continue;
          glm::quat q = between(glm::normalize(v1), glm::normalize(v2));
          const float angle = 2.0f * std::acos(std::clamp(std::fabs(q.w), 0.0f, 1.0f));
          const float limit = glm::radians(15.0f);
          if (angle > limit) q = glm::slerp(glm::quat(1, 0, 0, 0), q, limit / angle);
          const int parent = trg.parent(j);
          const glm::quat pw = parent >= 0 ? pose.world[parent].rotation : glm::quat(1, 0, 0, 0);
          pose.local_rotations[j] = glm::normalize(glm::inverse(pw) * (q * pose.world[j].rotation));
          forwardKinematics(trg, pose);
        }
      }
      const glm::vec3 pole = pose.world[g.chain.middle].translation - pose.world[g.chain.upper].translation;
      solveTwoBoneIkUnconstrained(trg, pose, g.chain, target, pole);
      changed = true;
    }
    if (changed) {
      for (int j = 0; j < nt; ++j) out.rotation(f, j) = pose.local_rotations[j];
    }
    for (std::size_t k = 0; k < goals.size(); ++k) {
      const Goal& g = goals[k];
      if (f < g.when.first || f > g.when.last) continue;
      const float e = glm::distance(pose.world[g.chain.end].translation, g.point);
      results[k].max_error_m = std::max(results[k].max_error_m, e);
      (g.foot ? rep.max_foot_slide_m : rep.max_hand_error_m) = std::max(g.foot ? rep.max_foot_slide_m : rep.max_hand_error_m, e);
    }
  }
  for (const Goal& g : goals) rep.stances += g.foot;
  rep.contacts = std::move(results);
}

}  // namespace

int rootMotionJoint(const Skeleton& s, const RoleMap& roles, const MotionClip* own) {
  const int hips = roles.joint(Role::kHips);
  if (hips <= 0) return 0;
  if (own && own->jointCount() == s.jointCount() && own->hasTranslation(hips)) return hips;
  return 0;
}

float legLength(const Skeleton& s, const RoleMap& roles) {
  float sum = 0.0f;
  int legs = 0;
  const Pose rest(s);
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const int thigh = roles.joint(Role::kThigh, side), calf = roles.joint(Role::kCalf, side), foot = roles.joint(Role::kFoot, side);
    if (thigh < 0 || calf < 0 || foot < 0) continue;
    sum += glm::distance(rest.world[thigh].translation, rest.world[calf].translation) +
           glm::distance(rest.world[calf].translation, rest.world[foot].translation);
    ++legs;
  }
  return legs > 0 ? sum / static_cast<float>(legs) : 0.0f;
}

namespace {
// Source joint for each target joint (`source_of`, -1 for none) and the rest alignment A (world,
// `align`), the source's rest turned by `yaw`; returns how many target joints are mapped.
int mapJoints(const Skeleton& trg, const RoleMap& trgRoles, const Pose& trgRest, const RoleMap& srcRoles, const Pose& srcRest,
              const glm::quat& yaw, std::vector<int>& sourceOf, std::vector<glm::quat>& align) {
  const int srcSpines = srcRoles.chainLength(Role::kSpine), trgSpines = trgRoles.chainLength(Role::kSpine);
  const int srcNecks = srcRoles.chainLength(Role::kNeck), trgNecks = trgRoles.chainLength(Role::kNeck);
  int mapped = 0;
  for (int j = 0; j < trg.jointCount(); ++j) {
    if (!trgRoles.role_of_joint[j]) continue;
    RoleKey k = *trgRoles.role_of_joint[j];
    RoleKey sk = k;
    // Chains of different lengths: map by position along the chain.
    if (k.role == Role::kSpine && trgSpines > 0) sk.index = std::min(srcSpines - 1, k.index * srcSpines / trgSpines);
    if (k.role == Role::kNeck && trgNecks > 0) sk.index = srcNecks > 0 ? std::min(srcNecks - 1, k.index * srcNecks / trgNecks) : -1;
    const int s = sk.index >= 0 ? srcRoles.joint(sk) : -1;
    if (s < 0) continue;
    sourceOf[j] = s;
    ++mapped;
    const RoleKey next = nextRole(k, trgRoles);
    const RoleKey srcNext = nextRole(sk, srcRoles);
    const int tj = trgRoles.joint(next), sj = srcRoles.joint(srcNext);
    if (tj >= 0 && sj >= 0 && !(next == k)) {
      const glm::vec3 dt = trgRest.world[tj].translation - trgRest.world[j].translation;
      const glm::vec3 ds = yaw * (srcRest.world[sj].translation - srcRest.world[s].translation);
      if (glm::length(dt) > 1e-6f && glm::length(ds) > 1e-6f) align[j] = between(glm::normalize(dt), glm::normalize(ds));
    }
  }
  return mapped;
}
}  // namespace

MotionClip retargetClip(const Skeleton& src, const RoleMap& srcRoles, const MotionClip& clip, const Skeleton& trg,
                        const RoleMap& trgRoles, const RetargetOptions& options, RetargetReport* report) {
  if (clip.jointCount() != src.jointCount() || clip.frameCount() < 1) {
    throw std::invalid_argument("retarget: expected a motion of the source's " + std::to_string(src.jointCount()) + " joints, got one of " +
                                std::to_string(clip.jointCount()));
  }
  requireBodyRoles(src, srcRoles);
  requireBodyRoles(trg, trgRoles);
  const Pose srcRest(src), trgRest(trg);
  // The source's world turned about +Y so that it faces where the target faces (a rig built
  // facing -Z walks forward, not backwards): its bones, its root motion and its hand points.
  // Rests that stand upright only; a rest whose facing is not given (arms and legs over one
  // another) is not turned.
  const auto upright = [](const Skeleton& s, const RoleMap& r) {
    try {
      return measureBody(s, r).upright;
    } catch (const std::invalid_argument&) {
      return false;
    }
  };
  const bool bothStand = upright(src, srcRoles) && upright(trg, trgRoles);
  const glm::vec3 facingS = restFacing(src, srcRoles, srcRest), facingT = restFacing(trg, trgRoles, trgRest);
  const float turn = bothStand && glm::length(facingS) > 0.5f && glm::length(facingT) > 0.5f
                         ? std::atan2(glm::cross(facingS, facingT).y, glm::dot(facingS, facingT))
                         : 0.0f;
  const glm::quat yaw = glm::angleAxis(turn, glm::vec3(0.0f, 1.0f, 0.0f)), unyaw = glm::inverse(yaw);

  // Source joint for each target joint, and the rest alignment A (world).
  const int n = trg.jointCount();
  std::vector<int> sourceOf(n, -1);
  std::vector<glm::quat> align(n, glm::quat(1, 0, 0, 0));
  const int mapped = mapJoints(trg, trgRoles, trgRest, srcRoles, srcRest, yaw, sourceOf, align);

  // Root motion: the source hips' world position, scaled by the leg lengths about the origin on
  // the ground plane, and above the floor in height. The source's floor is the lowest any joint
  // comes in its motion; the target's is its rest's lowest joint when it stands on or above
  // y = 0, else (a BVH rest hung around the hips) the source's floor scaled.
  const int hipsS = srcRoles.joint(Role::kHips), hipsT = trgRoles.joint(Role::kHips);
  const float legS = legLength(src, srcRoles), legT = legLength(trg, trgRoles);
  if (!(legS > 1e-6f) || !(legT > 1e-6f)) {
    throw std::invalid_argument("retarget: expected legs of non-zero length, found " + std::to_string(legS) + " m (source) and " +
                                std::to_string(legT) + " m (target)");
  }
  const float scale = legT / legS;
  const std::vector<glm::vec3> ws = worldPositions(src, clip);
  float floorS = std::numeric_limits<float>::max();
  for (const glm::vec3& p : ws) floorS = std::min(floorS, p.y);
  float lowestT = trgRest.world[0].translation.y;
  for (int j = 0; j < n; ++j) lowestT = std::min(lowestT, trgRest.world[j].translation.y);
  const float floorT = lowestT >= -0.01f * legT ? lowestT : floorS * scale;
  const glm::vec3 restHipsS = srcRest.world[hipsS].translation, restHipsT = trgRest.world[hipsT].translation;
  // Heights scale so that standing maps to standing: the hips above the lowest joint in each
  // rig's rest shape (legs straight down; where the rest stands does not matter), so that the
  // target stands at its own hip height, feet on the floor, however its feet and pelvis differ
  // from the source's. The leg ratio alone left a Mixamo character 5 cm in the floor.
  float lowestRestS = srcRest.world[0].translation.y;
  for (int j = 0; j < src.jointCount(); ++j) lowestRestS = std::min(lowestRestS, srcRest.world[j].translation.y);
  const float standS = restHipsS.y - lowestRestS, standT = restHipsT.y - lowestT;
  // Only rests that stand give such heights (a Z-up or lying rest has none along Y): else the legs.
  const float heightScale = bothStand && standS > 1e-6f && standT > 1e-6f ? standT / standS : scale;
  const int carrier = options.motion_joint >= 0 && options.motion_joint < n ? options.motion_joint : rootMotionJoint(trg, trgRoles, nullptr);

  RawClip out = makeRestClip(trg, clip.frameCount(), clip.frameTime(), clip.hingeCount(), clip.moverCount());
  out.hinge_angles = clip.raw().hinge_angles;
  out.mover_offsets = clip.raw().mover_offsets;
  if (carrier != 0) {
    out.addTranslationTrack(carrier, trg.restOffset(carrier));
  }
  Pose srcPose(src), trgPose(trg);
  for (int f = 0; f < clip.frameCount(); ++f) {
    poseAtFrame(src, clip, f, srcPose);
    const glm::vec3 travel = yaw * (srcPose.world[hipsS].translation - restHipsS);  // turned; yaw keeps y
    const glm::vec3 goal(restHipsT.x + travel.x * scale, floorT + (srcPose.world[hipsS].translation.y - floorS) * heightScale,
                         restHipsT.z + travel.z * scale);
    // Parent before child: each joint's world rotation is set, then its local follows.
    setRestPose(trg, trgPose);
    for (int j = 0; j < n; ++j) {
      const int p = trg.parent(j);
      const glm::quat parentWorld = p < 0 ? glm::quat(1, 0, 0, 0) : trgPose.world[p].rotation;
      glm::quat local = trg.restRotation(j);
      if (sourceOf[j] >= 0) {
        const int s = sourceOf[j];
        const glm::quat world =
            yaw * srcPose.world[s].rotation * glm::inverse(srcRest.world[s].rotation) * unyaw * align[j] * trgRest.world[j].rotation;
        local = glm::normalize(glm::inverse(parentWorld) * world);
      }
      trgPose.local_rotations[j] = local;
      trgPose.world[j].rotation = parentWorld * local;
    }
    // Then the carrier's translation puts the hips at the goal.
    forwardKinematics(trg, trgPose);
    const glm::vec3 miss = goal - trgPose.world[hipsT].translation;
    const int cp = trg.parent(carrier);
    trgPose.local_translations[carrier] += cp < 0 ? miss : glm::inverse(trgPose.world[cp].rotation) * miss;
    for (int j = 0; j < n; ++j) out.rotation(f, j) = trgPose.local_rotations[j];
    out.translation(f, carrier) = trgPose.local_translations[carrier];
  }
  RetargetReport rep;
  rep.root_scale = scale;
  rep.mapped_joints = mapped;
  rep.motion_joint = carrier;
  rep.turn_radians = turn;
  MotionClip built = buildClip(trg, out);
  if (options.contacts) {
    ContactOptions turned = *options.contacts;
    for (HandContact& h : turned.hands) h.point = yaw * h.point;
    keepContacts(src, srcRoles, ws, floorS, trg, trgRoles, turned, built, out, rep);
    built = buildClip(trg, std::move(out));
  }
  if (report) *report = rep;
  return built;
}

}  // namespace kine
