#include "formats/motion_file.h"

#include <cstdio>
#include <stdexcept>

#include "formats/action_task.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "kine/rig/body_measure.h"
#include "kine/rig/clip_edit.h"
#include "learn/bake.h"

namespace kine::formats {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

BvhAnimation readBvh(const std::string& path, const BvhReadOptions& options, BvhFile* file) {
  BvhFile parsed = parseBvh(readText(path), path);
  BvhAnimation a;
  try {
    a = toAnimation(parsed, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
  if (file) *file = std::move(parsed);
  return a;
}

GltfUnitsGuess guessGltfUnits(const Skeleton& skeleton) {
  GltfUnitsGuess out;
  out.size_units = rigSize(skeleton);
  if (out.size_units > 0 && (out.size_units < kPlausibleHeightMin || out.size_units > kPlausibleHeightMax)) {
    const BvhUnitsGuess g = guessUnitsOfSize(out.size_units);
    if (!g.name.empty() && g.metres_per_unit != 1.0) {
      out.metres_per_unit = g.metres_per_unit;
      out.name = g.name;
    }
  }
  return out;
}

MotionFile readMotion(const std::string& path) {
  MotionFile m;
  if (endsWith(path, ".bvh")) {
    BvhAnimation a = readBvh(path);
    m.skeleton = std::move(a.skeleton);
    m.clip = std::move(a.clip);
    m.metres_per_unit = a.metres_per_unit;
    if (a.units_guessed) m.notes.push_back(a.units_note);
    if (restStandsAlongZ(m.skeleton)) {
      Motion turned = turnWorld(m.skeleton, m.clip, glm::inverse(yUpToZUp()));
      m.skeleton = std::move(turned.skeleton);
      m.clip = std::move(turned.clip);
      m.notes.push_back("the rest stands along Z (a Z-up file): turned to +Y up");
    }
  } else if (endsWith(path, ".gltf") || endsWith(path, ".glb")) {
    GltfAnimation a = readGltf(path);
    m.skeleton = std::move(a.skeleton);
    m.clip = std::move(a.clip);
    m.start_time_s = a.start_time;
    for (const std::string* note : {&a.skin_note, &a.pose_note, &a.time_note}) {
      if (!note->empty()) m.notes.push_back(*note);
    }
    const GltfUnitsGuess g = guessGltfUnits(m.skeleton);
    if (g.metres_per_unit != 1.0) {
      Motion scaled = scaleMotion(m.skeleton, m.clip, g.metres_per_unit);
      m.skeleton = std::move(scaled.skeleton);
      m.clip = std::move(scaled.clip);
      m.metres_per_unit = g.metres_per_unit;
      char buf[200];
      std::snprintf(buf, sizeof buf, "units: %s, not glTF's metres (guessed from a %.1f-unit tall rig, as a converter from FBX leaves it)",
                    g.name.c_str(), g.size_units);
      m.notes.push_back(buf);
    }
  } else if (endsWith(path, ".json")) {
    const LoadedAction action = loadAction(path);
    m.skeleton = action.task->skeleton();
    try {
      m.clip = learn::bakeRecorded(*action.task, action.file.recorded);
    } catch (const std::invalid_argument& e) {
      throw InputError(path + ": " + e.what());
    }
  } else {
    throw InputError(path + ": expected a motion file, .bvh, .gltf, .glb or a kine action.json, by its extension");
  }
  m.roles = mapRoles(m.skeleton);
  return m;
}

}  // namespace kine::formats
