#include "kine/contact.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kine {

namespace {
bool senses(const ObjectRule& r) { return r.role == ContactRole::kSensor || r.role == ContactRole::kGrasp; }
}  // namespace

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
    if ((!r.bodies.empty() && r.bodies.size() != bodies) || (!r.sensing.empty() && r.sensing.size() != bodies)) {
      throw std::invalid_argument("contact rules for '" + name + "': expected a flag per body box (" + std::to_string(bodies) + "), got " +
                                  std::to_string(r.bodies.size()));
    }
    if (!(std::isfinite(r.margin) && r.margin >= 0.0f)) throw std::invalid_argument("contact rules for '" + name + "': expected a margin of at least 0");
    if (senses(r)) ++sensors;
    if (r.only_while_sensing >= 0) {
      if (r.only_while_sensing >= static_cast<int>(objects) || !senses(rules.objects[r.only_while_sensing])) {
        throw std::invalid_argument("contact rules for '" + name + "': expected only_while_sensing to name a sensor object, got " +
                                    std::to_string(r.only_while_sensing));
      }
    }
  }
  if (sensors > 64) throw std::invalid_argument("contact rules: expected at most 64 sensors, got " + std::to_string(sensors));
}

int sensorBit(const ContactRules& rules, int object) {
  if (object < 0 || object >= static_cast<int>(rules.objects.size()) || !senses(rules.objects[object])) return -1;
  int bit = 0;
  for (int o = 0; o < object; ++o) bit += senses(rules.objects[o]);
  return bit;
}

ContactReport queryContacts(const CollisionWorld& world, const CollisionState& state, const ContactRules& rules) {
  ContactReport report;
  const std::size_t objects = state.scene.size(), bodies = state.body.size();
  // Sensors first: an obstacle's allowance may depend on them.
  int bit = 0;
  for (std::size_t o = 0; o < objects; ++o) {
    const ObjectRule& r = rules.objects[o];
    if (!senses(r)) continue;
    Obb zone = state.scene[o];
    zone.half_extents += glm::vec3(r.margin);
    const std::vector<unsigned char>& which = r.role == ContactRole::kSensor ? r.bodies : r.sensing;
    for (std::size_t b = 0; b < bodies; ++b) {
      if ((which.empty() || which[b]) && overlaps(state.body[b], zone)) {
        report.sensed |= std::uint64_t{1} << bit;
        break;
      }
    }
    ++bit;
  }
  int grasps = 0;  // sensor bits before object o, for a grasp's own bit
  for (std::size_t o = 0; o < objects; ++o) {
    const ObjectRule& r = rules.objects[o];
    const int own = grasps;
    grasps += senses(r);
    if ((r.role != ContactRole::kObstacle && r.role != ContactRole::kGrasp) || !state.scene_enabled[o]) continue;
    const int by = r.role == ContactRole::kGrasp ? own : r.only_while_sensing < 0 ? -1 : sensorBit(rules, r.only_while_sensing);
    const bool allowance = by < 0 || (report.sensed >> by & 1u);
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
