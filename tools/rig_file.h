// Reading the files the commands take as a rig: a BVH (its shape kept, to write it back) or
// a glTF skin, and telling files apart by their extension. What had to be guessed (a BVH's
// units, which of several skins) comes back as notes for the command to print on stderr.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "formats/bvh.h"
#include "kine/motion_clip.h"
#include "kine/skeleton.h"

namespace kine::cli {

bool endsWith(const std::string& s, const std::string& suffix);

struct RigOptions {
  std::string units;  // BVH: m, cm, mm, in or metres per unit; empty: guessed from the rig's height
  int skin = -1;      // glTF: which skin; -1: the first with the body roles
  std::string animation;  // glTF: the animation to read, by name or index; empty: the first
  // glTF: its world in metres, as glTF defines it, unless it is no human height in metres and
  // a standard unit makes it one (an FBX converter's centimetres: the character 170 units
  // tall); then scaled to metres (Rig::metres_per_unit) and said. `units` sets the unit.
  // For every command that reads a glTF rig (learn --character, retarget, export, inspect,
  // convert, view, render).
  bool gltf_units = false;
};

// Adds --units and --skin (with `prefix`, e.g. "source-") to a command.
void addRigOptions(CLI::App& cmd, RigOptions& options, const std::string& prefix = "", const std::string& what = "the rig");

struct Rig {
  Skeleton skeleton;
  MotionClip clip;
  std::optional<formats::BvhFile> bvh;  // the shape to write back, for a BVH rig
  double metres_per_unit = 1.0;
  bool animated = true;
  std::vector<int> joint_nodes;  // glTF: the node of each joint (-1 for a synthetic root); empty for BVH
  std::vector<std::string> notes;  // what was guessed, one line each ("units: cm (guessed ...)")
};

// .bvh, .gltf or .glb; throws formats::InputError for a malformed file and
// std::invalid_argument for another extension or a bad option. `want_motion`: a glTF without
// an animation is an error.
Rig loadRig(const std::string& path, bool want_motion, const RigOptions& options = {});

// Prints each note as "PATH: note" on stderr.
void printNotes(const std::string& path, const Rig& rig);

}  // namespace kine::cli
