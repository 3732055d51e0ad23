// A crowd: several characters, each with its own learned action, placed in one world and
// started at its own time. `kine crowd` builds one from a library of batch results
// (docs/batch.md) and writes it as one glTF scene (formats/crowd_gltf.h) and as one MAXScript
// (formats/crowd_maxscript.h). Every character keeps its clip's frame rate, which all share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "kine/biped.h"
#include "kine/motion_clip.h"
#include "kine/skeleton.h"

namespace kine::formats {

struct CrowdMember {
  const Skeleton* skeleton = nullptr;  // not owned; must outlive the writer's call
  const MotionClip* clip = nullptr;
  BipedOptions biped;                  // the Biped the skeleton was built from (MAXScript's biped.createNew)
  std::string label;                   // what it plays, for node names and comments: "short door-fk v1"
  std::string root_name;               // its root renamed, unique in the crowd ("Bip01_03"); joints that
                                       // start with the old root name get the new one
  glm::vec3 place{0.0f};               // added to its world positions (metres, our axes)
  int offset_frames = 0;               // its first frame plays at crowd frame offset_frames (>= 0)
};

// Frames of the crowd's timeline: the last frame any member plays, plus one.
int crowdFrameCount(const std::vector<CrowdMember>& crowd);

// The member's clip frame at each crowd frame: its first pose held until its offset, then its
// frames, then its last pose held to the end (`frames` crowd frames).
std::vector<int> crowdKeyFrames(const CrowdMember& member, int frames);

// The member's joint names in the crowd: root_name in place of the skeleton's root name.
std::vector<std::string> crowdJointNames(const CrowdMember& member);

// What the crowd's files will take, estimated before they are made (an upper bound within a
// few per cent): the glTF's animation data, float32 keys of every joint at every crowd frame
// (the writers hold it in memory about three times over), and the MAXScript's text, a line of
// about kMaxScriptKeyBytes per joint and frame.
constexpr std::uint64_t kMaxScriptKeyBytes = 160;
std::uint64_t estimateCrowdGltfBytes(const std::vector<CrowdMember>& crowd);
std::uint64_t estimateCrowdMaxScriptBytes(const std::vector<CrowdMember>& crowd);

// Throws std::invalid_argument for an empty crowd, a member without skeleton or clip (or one
// whose clip does not fit it), root names that repeat, a negative offset, or frame times that
// differ.
void checkCrowd(const std::vector<CrowdMember>& crowd);

}  // namespace kine::formats
