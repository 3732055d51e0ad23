// A crowd: several characters, each with its own learned action, placed in one world and
// started at its own time. `kine crowd` builds one from a library of batch results
// (docs/batch.md) and writes it as one glTF scene (formats/crowd_gltf.h) and as one MAXScript
// (formats/crowd_maxscript.h). Every character keeps its clip's frame rate, which all share.
// What members share is told by identity: members with the same `clip` play one variant (one
// key table in the files), members with the same `skeleton` are one character (one mesh and
// one set of inverse bind matrices), so a file grows by a small constant per member.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "formats/gltf.h"
#include "kine/biped.h"
#include "kine/motion_clip.h"
#include "kine/scene.h"
#include "kine/skeleton.h"

namespace kine::formats {

// The user's own character (a glTF rig with its skinned meshes, materials and textures) that a
// member shows in the glTF instead of its Biped's boxes. The file's data is written once per
// CrowdRig, its nodes once per member.
struct CrowdRig {
  std::string file;         // the .glb or .gltf
  GltfAnimation character;  // readGltf of `file` (its skin's skeleton and joint nodes), as kine retarget reads a target
};

struct CrowdMember {
  const Skeleton* skeleton = nullptr;  // not owned; must outlive the writer's call
  const MotionClip* clip = nullptr;    // members that play one variant point at one clip (and one skeleton)
  BipedOptions biped;                  // the Biped the skeleton was built from (MAXScript's biped.createNew)
  std::string label;                   // what it plays, for node names and comments: "short door-fk v1"
  std::string root_name;               // its root renamed, unique in the crowd ("Bip01_03"); joints that
                                       // start with the old root name get the new one
  glm::vec3 place{0.0f};               // added to its world positions (metres, our axes)
  int offset_frames = 0;               // its first frame plays at crowd frame offset_frames (>= 0)
  const Scene* scene = nullptr;        // its own scene (the wall, door and knob of the job that learned it),
                                       // in its frame, moved by `place`, the door swinging by the clip's
                                       // hinge tracks; none: the character alone. Members of one variant
                                       // point at one scene.
  // In the glTF, the member as the user's character: `rig` driven by `rig_clip` (the member's
  // motion retargeted onto rig->character.skeleton, on the same frames as `clip`; members of
  // one variant point at one). The MAXScript, and the layout, keep the Biped and `clip`.
  const CrowdRig* rig = nullptr;
  const MotionClip* rig_clip = nullptr;
};

// The ground a member takes in its own frame (before `place`; metres, our axes): its scene's
// boxes at every door angle its clip passes through and its body's joints at every frame, with
// `margin` around the body. x and z ranges.
struct CrowdFootprint {
  float min_x = 0, max_x = 0, min_z = 0, max_z = 0;
};
CrowdFootprint crowdFootprint(const CrowdMember& member, float margin = 0.15f);

// Places for members with these footprints: layout "grid" (ceil(sqrt(n)) columns along X, rows
// behind one another along -Z) or "line" (one row along X), centred on the origin, on the
// ground. Neighbours are `spacing` apart, or further where their footprints would come within
// `gap` of each other, so no two members' scenes or bodies overlap.
struct CrowdLayout {
  std::vector<glm::vec3> places;
  float column_spacing = 0, row_spacing = 0;  // what was used along X and along Z
};
CrowdLayout crowdLayout(const std::vector<CrowdFootprint>& footprints, const std::string& layout, float spacing, float gap = 0.1f);

// Frames of the crowd's timeline: the last frame any member plays, plus one.
int crowdFrameCount(const std::vector<CrowdMember>& crowd);

// Who shares what: member k plays variant variant_of[k] (variants numbered by first use) and is
// character character_of[k]; first_member_of_variant[v] and first_member_of_character[c] give
// the member whose clip or skeleton stands for the variant or character.
struct CrowdSharing {
  std::vector<int> variant_of, character_of;
  std::vector<int> first_member_of_variant, first_member_of_character;
};
CrowdSharing crowdSharing(const std::vector<CrowdMember>& crowd);

// The member's joint names in the crowd: root_name in place of the skeleton's root name.
std::vector<std::string> crowdJointNames(const CrowdMember& member);

// What the crowd's files will take, estimated before they are made (an upper bound within a
// few tens of per cent): the glTF's buffer (a key table per variant, a mesh per character, key
// times per distinct start and length) and its JSON (nodes, skins and channels per member);
// the MAXScript's key tables (a line of about kMaxScriptKeyBytes per joint and frame of each
// variant, per joint of the skeleton: a Biped keys most of its joints) and its per-member lines.
constexpr std::uint64_t kMaxScriptKeyBytes = 110;
constexpr std::uint64_t kGltfJointJsonBytes = 340;
std::uint64_t estimateCrowdGltfBytes(const std::vector<CrowdMember>& crowd);
std::uint64_t estimateCrowdMaxScriptBytes(const std::vector<CrowdMember>& crowd);

// The memory kine needs to build and write the crowd's files: the program, the actions read
// and their baked clips, and for a glTF the model with its buffer and the serialised copies
// (kGltfBufferMemoryFactor times the buffer) and tinygltf's JSON tree beside its text
// (kGltfJsonMemoryFactor times the JSON); the MAXScript is streamed a table at a time. An upper
// bound, measured against the peak resident memory by tools/bench/crowd_bench.cc.
constexpr std::uint64_t kGltfBufferMemoryFactor = 4;
constexpr std::uint64_t kGltfJsonMemoryFactor = 14;
std::uint64_t estimateCrowdMemoryBytes(const std::vector<CrowdMember>& crowd, bool gltf, bool maxscript);

// Throws std::invalid_argument for an empty crowd, a member without skeleton or clip (or one
// whose clip does not fit it), one clip played on two skeletons, root names that repeat, a
// negative offset, frame times that differ, or a rig without a rig_clip of its skeleton on the
// clip's frames.
void checkCrowd(const std::vector<CrowdMember>& crowd);

}  // namespace kine::formats
