#include "learn/recorded.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "kine/rig/biped_names.h"


namespace kine::learn {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string point(const glm::vec3& p) { return "[" + number(p.x) + ", " + number(p.y) + ", " + number(p.z) + "]"; }

// The acting arm's joints as poseFor sets them in `state` (and the other arm's, both arms driven).
std::vector<JointAngles> armJoints(const Task& task, StateIndex state) {
  const Skeleton& s = task.skeleton();
  float upper[3], middle, hand[3], otherUpper[3], otherMiddle, otherHand[3];
  task.armAngles(state, upper, middle, hand);
  task.otherArmAngles(state, otherUpper, otherMiddle, otherHand);
  const int count = task.options().both_arms ? 6 : 3;
  std::vector<JointAngles> joints(count);
  const std::pair<int, const float*> arm[] = {{task.arm().upper, upper},           {task.arm().middle, &middle},
                                              {task.arm().end, hand},              {task.otherArm().upper, otherUpper},
                                              {task.otherArm().middle, &otherMiddle}, {task.otherArm().end, otherHand}};
  for (int k = 0; k < count; ++k) {
    joints[k].joint = arm[k].first;
    joints[k].count = static_cast<int>(s.dofs(arm[k].first).size());
    for (int d = 0; d < joints[k].count; ++d) joints[k].radians[d] = arm[k].second[d];
  }
  return joints;
}

RecordedPose poseOf(const Task& task, TaskData* data, StateIndex state, bool event) {
  RecordedPose p;
  p.root = task.rootPosition(state);
  p.joints = armJoints(task, state);
  p.event = event;
  p.held = task.eventStage(state, event) == EventStage::kHeld;
  if (task.movedObject() >= 0) {
    p.has_object = true;
    p.object = task.objectAt(*data, state, event);
  }
  return p;
}

}  // namespace

EventStage eventStage(const RecordedPose& pose) {
  return pose.held ? EventStage::kHeld : pose.event ? EventStage::kAfter : EventStage::kBefore;
}

RecordedAction recordSolution(const Task& task, const Solution& sol) {
  if (sol.states.size() != sol.actions.size() + 1 || sol.event.size() != sol.states.size()) {
    throw std::invalid_argument("record: expected one more state than actions, and an event flag per state");
  }
  RecordedAction r;
  // The other arm hangs, as poseFor puts it (both arms driven: none fixed).
  if (!task.options().both_arms) {
    float upper[3], middle, hand[3];
    task.otherArmAngles(-1, upper, middle, hand);
    JointAngles hanging;
    hanging.joint = task.otherArm().upper;
    hanging.count = static_cast<int>(task.skeleton().dofs(hanging.joint).size());
    std::copy(upper, upper + hanging.count, hanging.radians);
    r.fixed.push_back(hanging);
  }
  r.actions = sol.actions;
  TaskData data(task);
  for (std::size_t k = 0; k < sol.states.size(); ++k) r.poses.push_back(poseOf(task, &data, sol.states[k], sol.event[k] != 0));
  r.reaches_goal = sol.reaches_goal;
  return r;
}

Replay replayActions(const Task& task, const std::vector<int>& actions) {
  Replay r;
  TaskData data(task);
  StateIndex state = reset(task, data, task.startState());
  r.solution.states.push_back(state);
  r.solution.event.push_back(0);
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const StepResult step = learn::step(task, data, state, actions[k]);
    const bool last = k + 1 == actions.size();
    if (step.terminal && (step.outcome != Outcome::kGoal || !last)) {
      r.failed = static_cast<int>(k);
      r.goal_before_end = step.outcome == Outcome::kGoal;
      return r;
    }
    state = step.next;
    r.solution.actions.push_back(actions[k]);
    r.solution.states.push_back(state);
    r.solution.event.push_back(data.event ? 1 : 0);
    if (last) r.solution.reaches_goal = step.outcome == Outcome::kGoal;
  }
  return r;
}

void checkShape(const Task& task, const RecordedAction& r) {
  if (r.poses.size() != r.actions.size() + 1) throw std::invalid_argument("bake: expected one more pose than actions");
  for (int a : r.actions) {
    if (a < 0 || a >= task.actionCount()) throw std::invalid_argument("bake: an action that is not one of the task's");
  }
  const Skeleton& s = task.skeleton();
  auto checkJoint = [&](const JointAngles& j) {
    if (j.joint < 0 || j.joint >= s.jointCount() || j.count != static_cast<int>(s.dofs(j.joint).size())) {
      throw std::invalid_argument("bake: a recorded joint that is not the skeleton's, or not all its degrees of freedom");
    }
  };
  for (const JointAngles& j : r.fixed) checkJoint(j);
  for (const RecordedPose& p : r.poses) {
    if (p.joints.size() != r.poses.front().joints.size()) throw std::invalid_argument("bake: poses that move different joints");
    for (std::size_t k = 0; k < p.joints.size(); ++k) {
      checkJoint(p.joints[k]);
      if (p.joints[k].joint != r.poses.front().joints[k].joint) throw std::invalid_argument("bake: poses that move different joints");
    }
  }
}

namespace {
// The fixed joints hold what the task holds them at; any other recorded there is at rest.
// Returns what differs, or "".
std::string checkFixed(const Task& task, const RecordedAction& r, double degrees) {
  const Skeleton& s = task.skeleton();
  const RecordedAction expected = recordSolution(task, Solution{{}, {task.startState()}, {0}, false});
  for (const JointAngles& got : r.fixed) {
    bool held = false;
    for (const JointAngles& want : expected.fixed) held = held || want.joint == got.joint;
    for (int d = 0; d < got.count && !held; ++d) {
      const double g = got.radians[d] * 180.0 / kPi;
      if (std::fabs(g) > degrees) {
        return "in the fixed joints: " + s.name(got.joint) + " " + s.dofs(got.joint)[d].name + " is " + number(g) +
               " degrees; the task does not move it (0)";
      }
    }
  }
  for (const JointAngles& want : expected.fixed) {
    const JointAngles* got = nullptr;
    for (const JointAngles& j : r.fixed) {
      if (j.joint == want.joint) got = &j;
    }
    for (int d = 0; d < want.count; ++d) {
      const double w = want.radians[d] * 180.0 / kPi, g = got ? got->radians[d] * 180.0 / kPi : 0.0;
      if (!got || std::fabs(g - w) > degrees) {
        return "in the fixed joints: " + s.name(want.joint) + " " + s.dofs(want.joint)[d].name + " is " +
               (got ? number(g) + " degrees" : std::string("not recorded")) + "; the task holds it at " + number(w);
      }
    }
  }
  return {};
}
}  // namespace

Verification verifyRecorded(const Task& task, const RecordedAction& r, double degrees, double metres) {
  Verification v;
  auto fail = [&](int step, const std::string& why) {
    v.ok = false;
    v.step = step;
    v.why = why;
    return v;
  };
  try {
    checkShape(task, r);
  } catch (const std::invalid_argument& e) {
    return fail(0, e.what());
  }
  const Skeleton& s = task.skeleton();
  TaskData data(task);
  // Compares the recorded pose `k` with the task's in `state`.
  auto compare = [&](int k, StateIndex state) -> std::string {
    const RecordedPose& recorded = r.poses[k];
    const RecordedPose simulated = poseOf(task, &data, state, data.event);
    if (recorded.event != simulated.event) {
      return std::string("the event (") + task.eventName() + ") is recorded as " + (recorded.event ? "happened" : "not happened") +
             "; the task simulates " + (simulated.event ? "happened" : "not happened");
    }
    if (recorded.held != simulated.held) {
      return std::string("the door is recorded as ") + (recorded.held ? "held" : "not held") + "; the task simulates it " +
             (simulated.held ? "held" : "not held");
    }
    if (glm::length(recorded.root - simulated.root) > metres) {
      return "the root is at " + point(recorded.root) + "; the task simulates " + point(simulated.root);
    }
    if (simulated.has_object && (!recorded.has_object || glm::length(recorded.object - simulated.object) > metres)) {
      return "the " + task.options().object + " is " + (recorded.has_object ? "at " + point(recorded.object) : std::string("not recorded")) +
             "; the task simulates " + point(simulated.object);
    }
    // The recorded joints the task moves must hold its angles; the others (not moved) their rest.
    for (const JointAngles& sim : simulated.joints) {
      const JointAngles* rec = nullptr;
      for (const JointAngles& j : recorded.joints) {
        if (j.joint == sim.joint) rec = &j;
      }
      for (int d = 0; d < sim.count; ++d) {
        const double want = sim.radians[d] * 180.0 / kPi;
        const double got = rec ? rec->radians[d] * 180.0 / kPi : 0.0;
        if (std::fabs(got - want) > degrees) {
          return s.name(sim.joint) + " " + s.dofs(sim.joint)[d].name + " is " + (rec ? number(got) + " degrees" : std::string("not recorded")) +
                 "; the task simulates " + number(want);
        }
      }
    }
    // Any other recorded joint is one the task does not move: it must be at rest (zero).
    for (const JointAngles& rec : recorded.joints) {
      bool moved = false;
      for (const JointAngles& sim : simulated.joints) moved = moved || sim.joint == rec.joint;
      if (moved) continue;
      for (int d = 0; d < rec.count; ++d) {
        const double got = rec.radians[d] * 180.0 / kPi;
        if (std::fabs(got) > degrees) {
          return s.name(rec.joint) + " " + s.dofs(rec.joint)[d].name + " is " + number(got) + " degrees; the task does not move it (0)";
        }
      }
    }
    return {};
  };
  if (std::string why = checkFixed(task, r, degrees); !why.empty()) return fail(0, why);
  StateIndex state = reset(task, data, task.startState());
  v.solution.states.push_back(state);
  v.solution.event.push_back(0);
  if (std::string why = compare(0, state); !why.empty()) return fail(0, "at the start: " + why);
  for (std::size_t k = 0; k < r.actions.size(); ++k) {
    const std::string name = "action " + std::to_string(k + 1) + " '" + task.action(r.actions[k]).name + "'";
    const StepResult step = learn::step(task, data, state, r.actions[k]);
    const bool last = k + 1 == r.actions.size();
    if (step.terminal && step.outcome != Outcome::kGoal) {
      std::string why = "it enters a forbidden state or leaves the route";
      if (step.outcome == Outcome::kCollision) {
        const bool event = task.eventDimension() >= 0 ? task.space().coordinate(step.next, task.eventDimension()) >= 1 : data.event;
        why = evaluateState(task, data, step.next, event) == Outcome::kCollision
                  ? "its end state collides"
                  : "it collides on its way (a frame the bake plays between its two states meets the scene)";
      }
      return fail(static_cast<int>(k) + 1, name + " is not a legal move: " + why);
    }
    if (step.terminal && !last) return fail(static_cast<int>(k) + 1, name + " reaches the goal, and more actions follow it");
    state = step.next;
    v.solution.actions.push_back(r.actions[k]);
    v.solution.states.push_back(state);
    v.solution.event.push_back(data.event ? 1 : 0);
    if (last) v.solution.reaches_goal = step.outcome == Outcome::kGoal;
    if (std::string why = compare(static_cast<int>(k) + 1, state); !why.empty()) return fail(static_cast<int>(k) + 1, "after " + name + ": " + why);
  }
  if (r.reaches_goal && !v.solution.reaches_goal) {
    return fail(static_cast<int>(r.actions.size()), "the recording says it reaches the goal; the re-simulated actions end before it");
  }
  if (!r.reaches_goal && v.solution.reaches_goal) {
    return fail(static_cast<int>(r.actions.size()), "the recording says it does not reach the goal; the re-simulated actions do");
  }
  v.ok = true;
  v.step = static_cast<int>(r.actions.size());
  return v;
}

}  // namespace kine::learn
