#include "tools/rig_file.h"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "formats/gltf.h"
#include "formats/input_error.h"
#include "formats/motion_file.h"
#include "kine/rig/body_measure.h"
#include "kine/rig/clip_edit.h"
#include "tools/commands.h"

namespace kine::cli {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void addRigOptions(CLI::App& cmd, RigOptions& o, const std::string& prefix, const std::string& what) {
  cmd.add_option("--" + prefix + "units", o.units,
                 "Units of " + what + " (BVH, or glTF): m, cm, mm, in or metres per unit (default: guessed from a human height for a BVH; glTF's "
                 "metres unless the rig is no human height in them and a converter's centimetres make it one; said)");
  cmd.add_option("--" + prefix + "skin", o.skin, "glTF skin of " + what + " (default: the first with the body roles)")
      ->check(integerIn(0, 1 << 20));
}

Rig loadRig(const std::string& path, bool wantMotion, const RigOptions& options) {
  if (endsWith(path, ".bvh")) {
    formats::BvhReadOptions ro;
    if (!options.units.empty()) ro.metres_per_unit = formats::parseRigUnits(options.units);
    formats::BvhFile file;
    formats::BvhAnimation a = formats::readBvh(path, ro, &file);
    Rig rig{std::move(a.skeleton), std::move(a.clip), std::move(file), a.metres_per_unit, true, {}, {}};
    if (a.units_guessed) rig.notes.push_back(a.units_note);
    // A motion whose rest stands along Z (Blender's exporter writes an armature built in
    // Blender so) is turned to kine's +Y up; a target keeps its own axes (its file is written
    // back in them).
    if (wantMotion) {
      if (restStandsAlongZ(rig.skeleton)) {
        Motion turned = turnWorld(rig.skeleton, rig.clip, glm::inverse(yUpToZUp()));
        rig.skeleton = std::move(turned.skeleton);
        rig.clip = std::move(turned.clip);
        rig.notes.push_back("the rest stands along Z (a Z-up file): turned to +Y up");
      }
    }
    return rig;
  }
  if (endsWith(path, ".gltf") || endsWith(path, ".glb")) {
    formats::GltfReadOptions go;
    go.skin = options.skin;
    if (!options.animation.empty()) {
      const bool index = options.animation.find_first_not_of("0123456789") == std::string::npos && options.animation.size() < 9;
      if (index) go.animation = std::stoi(options.animation);
      else go.animation_name = options.animation;
    }
    formats::GltfAnimation a = formats::readGltf(path, go);
    if (wantMotion && !a.animated) throw formats::InputError(path + ": expected an animation to retarget, found none");
    Rig rig{std::move(a.skeleton), std::move(a.clip), std::nullopt, 1.0, a.animated, std::move(a.joint_nodes), {}};
    if (options.gltf_units) {
      double mpu = 1.0;
      char buf[200] = "";
      if (!options.units.empty()) {
        mpu = formats::parseRigUnits(options.units);
        if (mpu != 1.0) {
          std::snprintf(buf, sizeof buf, "units: %s (--units), the character %.3f m tall", options.units.c_str(), rigSize(rig.skeleton) * mpu);
        }
      } else if (const formats::GltfUnitsGuess g = formats::guessGltfUnits(rig.skeleton); g.metres_per_unit != 1.0) {
        mpu = g.metres_per_unit;
        std::snprintf(buf, sizeof buf, "units: %s, not glTF's metres (guessed from a %.1f-unit tall rig, as a converter from FBX leaves it; --units to set)",
                      g.name.c_str(), g.size_units);
      }
      if (mpu != 1.0) {
        Motion scaled = scaleMotion(rig.skeleton, rig.clip, mpu);
        rig.skeleton = std::move(scaled.skeleton);
        rig.clip = std::move(scaled.clip);
        rig.metres_per_unit = mpu;
        rig.notes.push_back(buf);
      }
    }
    if (!a.skin_note.empty()) rig.notes.push_back(a.skin_note);
    if (!a.pose_note.empty()) rig.notes.push_back(a.pose_note);
    if (wantMotion && !a.time_note.empty()) rig.notes.push_back(a.time_note);
    return rig;
  }
  throw std::invalid_argument("expected a .bvh, .gltf or .glb file, got '" + path + "'");
}

void printNotes(const std::string& path, const Rig& rig) {
  for (const std::string& n : rig.notes) std::cerr << path << ": " << n << "\n";
}

}  // namespace kine::cli
