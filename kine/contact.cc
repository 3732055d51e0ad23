#include "kine/contact.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kine {

ContactRules obstacleRules(const CollisionWorld& world) {
  ContactRules r;
  r.objects.resize(world.scene().objects.size());
  return r;
}

void validate(const CollisionWorld& world, const ContactRules& rules) {
  const std::size_t objects = world.scene().objects.size(), bodies = world.bodyBoxes().size();
  if (rules.objects.size() != objects) {
    throw std::invalid_argument("contact rules: expected one rule per scene object (" + std::to_string(objects) + "), got " +
                                std::to_string(rules.objects.size()));
  }
  int sensors = 0;
  for (std::size_t o = 0; o < objects; ++o) {
    const ObjectRule& r = rules.objects[o];
    const std::string& name = world.scene().objects[o].name;
    if (!r.bodies.empty() && r.bodies.size() != bodies) {
      throw std::invalid_argument("contact rules for '" + name + "': expected a flag per body box (" + std::to_string(bodies) + "), got " +
                                  std::to_string(r.bodies.size()));
    }
    if (!(std::isfinite(r.margin) && r.margin >= 0.0f)) throw std::invalid_argument("contact rules for '" + name + "': expected a margin of at least 0");
    if (r.role == ContactRole::kSensor) ++sensors;
    if (r.only_while_sensing >= 0) {
      if (r.only_while_sensing >= static_cast<int>(objects) || rules.objects[r.only_while_sensing].role != ContactRole::kSensor) {
        throw std::invalid_argument("contact rules for '" + name + "': expected only_while_sensing to name a sensor object, got " +
                                    std::to_string(r.only_while_sensing));
      }
    }
  }
  if (sensors > 64) throw std::invalid_argument("contact rules: expected at most 64 sensors, got " + std::to_string(sensors));
}

int sensorBit(const ContactRules& rules, int object) {
  if (object < 0 || object >= static_cast<int>(rules.objects.size()) || rules.objects[object].role != ContactRole::kSensor) return -1;
  int bit = 0;
  for (int o = 0; o < object; ++o) bit += rules.objects[o].role == ContactRole::kSensor;
  return bit;
}

ContactReport queryContacts(const CollisionWorld& world, const CollisionState& state, const ContactRules& rules) {
  ContactReport report;
  const std::size_t objects = state.scene.size(), bodies = state.body.size();
  // Sensors first: an obstacle's allowance may depend on them.
  int bit = 0;
  for (std::size_t o = 0; o < objects; ++o) {
    const ObjectRule& r = rules.objects[o];
    if (r.role != ContactRole::kSensor) continue;
    Obb zone = state.scene[o];
    zone.half_extents += glm::vec3(r.margin);
    for (std::size_t b = 0; b < bodies; ++b) {
      if ((r.bodies.empty() || r.bodies[b]) && overlaps(state.body[b], zone)) {
        report.sensed |= std::uint64_t{1} << bit;
        break;
      }
    }
    ++bit;
  }
  for (std::size_t o = 0; o < objects; ++o) {
    const ObjectRule& r = rules.objects[o];
    if (r.role != ContactRole::kObstacle || !state.scene_enabled[o]) continue;
    const bool allowance = r.only_while_sensing < 0 || (report.sensed >> sensorBit(rules, r.only_while_sensing) & 1u);
    for (std::size_t b = 0; b < bodies; ++b) {
      if (!overlaps(state.body[b], state.scene[o])) continue;
      if (allowance && !r.bodies.empty() && r.bodies[b]) continue;
      report.collision = true;
      report.first = {ContactKind::kBodyScene, static_cast<int>(b), static_cast<int>(o)};
      return report;
    }
  }
  if (rules.body_body) {
    for (const BodyPair& p : world.bodyPairs()) {
      if (overlaps(state.body[p.a], state.body[p.b])) {
        report.collision = true;
        report.first = {ContactKind::kBodyBody, p.a, p.b};
        return report;
      }
    }
  }
  return report;
}

ContactReport sweptContacts(const CollisionWorld& world, const Skeleton& skeleton, Pose& pose, CollisionState& state,
                            const ContactRules& rules, const glm::vec3& move, int samples) {
  ContactReport all;
  const glm::vec3 root = pose.local_translations[0];
  for (int k = 1; k < samples; ++k) {
    pose.local_translations[0] = root + move * (static_cast<float>(k) / static_cast<float>(samples));
    forwardKinematics(skeleton, pose);
    updateBodyBoxes(world, pose, state);
    const ContactReport r = queryContacts(world, state, rules);
    all.sensed |= r.sensed;
    if (r.collision) {
      all.collision = true;
      all.first = r.first;
      return all;
    }
  }
  return all;
}

}  // namespace kine
