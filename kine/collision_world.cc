#include "kine/collision_world.h"

#include <glm/gtc/quaternion.hpp>

namespace kine {

namespace {
Obb toWorld(const Transform& t, const Obb& local) {
  const glm::mat3 r = glm::mat3_cast(t.rotation);
  Obb w;
  w.center = t.translation + r * local.center;
  w.axes = r * local.axes;
  w.half_extents = local.half_extents;
  return w;
}
}  // namespace

CollisionWorld::CollisionWorld(const Skeleton& skeleton, Scene scene)
    : box_of_joint_(skeleton.jointCount(), -1), scene_(std::move(scene)) {
  for (int j = 0; j < skeleton.jointCount(); ++j) {
    if (!skeleton.box(j)) continue;
    box_of_joint_[j] = static_cast<int>(body_boxes_.size());
    body_boxes_.push_back({j, *skeleton.box(j)});
    body_names_.push_back(skeleton.name(j));
  }
  const Pose rest(skeleton);
  std::vector<Obb> restBoxes;
  for (const BodyBox& b : body_boxes_) restBoxes.push_back(toWorld(rest.world[b.joint], b.local));
  for (int a = 0; a < static_cast<int>(body_boxes_.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(body_boxes_.size()); ++b) {
      const int ja = body_boxes_[a].joint, jb = body_boxes_[b].joint;
      const bool parentChild = skeleton.parent(jb) == ja || skeleton.parent(ja) == jb;
      const bool siblings = skeleton.parent(ja) == skeleton.parent(jb);
      if (parentChild || siblings || overlaps(restBoxes[a], restBoxes[b])) continue;
      body_pairs_.push_back({a, b});
    }
  }
}

CollisionState::CollisionState(const CollisionWorld& world)
    : body(world.bodyBoxes().size()),
      scene(world.scene().objects.size()),
      hinge_angles(world.scene().hinges.size(), 0.0f),
      mover_offsets(world.scene().movers.size(), glm::vec3(0.0f)),
      scene_enabled(world.scene().objects.size(), 1) {
  contacts.reserve(world.bodyPairs().size() + world.bodyBoxes().size() * world.scene().objects.size());
  updateSceneBoxes(world, *this);
}

void updateBodyBoxes(const CollisionWorld& world, const Pose& pose, CollisionState& state) {
  const std::span<const BodyBox> boxes = world.bodyBoxes();
  for (std::size_t i = 0; i < boxes.size(); ++i) state.body[i] = toWorld(pose.world[boxes[i].joint], boxes[i].local);
}

void updateSceneBoxes(const CollisionWorld& world, CollisionState& state) {
  const Scene& scene = world.scene();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) state.scene[i] = worldBox(scene, static_cast<int>(i), state.hinge_angles, state.mover_offsets);
}

bool anyCollision(const CollisionWorld& world, const CollisionState& state) {
  const std::size_t objects = state.scene.size();
  for (std::size_t o = 0; o < objects; ++o) {
    if (!state.scene_enabled[o]) continue;
    for (const Obb& b : state.body) {
      if (overlaps(b, state.scene[o])) return true;
    }
  }
  if (state.body_body) {
    for (const BodyPair& p : world.bodyPairs()) {
      if (overlaps(state.body[p.a], state.body[p.b])) return true;
    }
  }
  return false;
}

int findCollisions(const CollisionWorld& world, CollisionState& state) {
  state.contacts.clear();
  for (std::size_t o = 0; o < state.scene.size(); ++o) {
    if (!state.scene_enabled[o]) continue;
    for (std::size_t b = 0; b < state.body.size(); ++b) {
      if (overlaps(state.body[b], state.scene[o])) {
        state.contacts.push_back({ContactKind::kBodyScene, static_cast<int>(b), static_cast<int>(o)});
      }
    }
  }
  if (state.body_body) {
    for (const BodyPair& p : world.bodyPairs()) {
      if (overlaps(state.body[p.a], state.body[p.b])) state.contacts.push_back({ContactKind::kBodyBody, p.a, p.b});
    }
  }
  return static_cast<int>(state.contacts.size());
}

std::string describe(const CollisionWorld& world, const Contact& c) {
  const std::string& other =
      c.kind == ContactKind::kBodyScene ? world.scene().objects[c.other].name : world.bodyName(c.other);
  return world.bodyName(c.body) + " / " + other;
}

}  // namespace kine
