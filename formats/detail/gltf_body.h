// One character as kine's glTF writers put it into a tinygltf model: its joints as nodes (posed
// as the clip's first frame), a skin with inverse bind matrices from the rest pose, the body
// boxes as one rigidly skinned mesh, and its joints' animation channels. `kine export` writes
// one character with these; `kine crowd` (formats/crowd_gltf.h) writes many. Internal to
// formats (tinygltf is only declared here).
#pragma once

#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "formats/detail/gltf_pack.h"
#include "formats/gltf.h"
#include "kine/motion_clip.h"
#include "kine/skeleton.h"

namespace tinygltf {
class Model;
class TinyGLTF;
struct Animation;
}  // namespace tinygltf

namespace kine::formats::detail {

// A character's data in buffer 0, which characters of one skeleton share: the inverse bind
// matrices and the body mesh's vertex accessors (-1: none, a skeleton without boxes).
struct GltfCharacterData {
  int inverse_bind = -1;
  int positions = -1, normals = -1, joints = -1, weights = -1;
};

struct GltfCharacterStyle {
  int scene = 0;                         // the scene whose roots get the body node (and the root joint)
  int parent = -1;                       // the node the root joint goes under; -1: a root of `scene`
  std::vector<std::string> joint_names;  // empty: the skeleton's own names
  std::string skin_name = "body", mesh_name = "body boxes", body_node_name = "body";
  int material = -1;                     // -1: a new material "body" (only when there are boxes)
  const GltfCharacterData* shared = nullptr;  // data of an earlier character of the same skeleton; none: written anew
};

struct GltfCharacterNodes {
  int first_joint = 0;  // joint j is node first_joint + j
  int skin = -1;
  int body = -1;        // the skinned mesh's node; -1 when the skeleton has no boxes
  GltfCharacterData data;  // the accessors it uses (the shared ones, or those it wrote)
};

// The skinned mesh node is a root of the scene (glTF ignores a skinned node's own transform),
// so a character is moved by its root joint's parent (`parent`), not by the mesh node.
GltfCharacterNodes addCharacter(tinygltf::Model& m, GltfPacker& pack, const Skeleton& s, const MotionClip& clip,
                                const GltfCharacterStyle& style = {});

// The values of the joints' channels, one key per entry of `frames` (key k takes clip frame
// frames[k]), as accessors that channels of any character of the skeleton may use: the root's
// translation always; every other joint's translation when it has a track; rotations of the
// joints that move, with their sign continuous from key to key.
struct GltfChannelOutput {
  int joint = 0;
  const char* path = "rotation";  // "translation" or "rotation"
  int output = -1;                // the accessor of the values
};
std::vector<GltfChannelOutput> addCharacterChannelOutputs(GltfPacker& pack, const Skeleton& s, const MotionClip& clip, const std::vector<int>& frames);

// The joints' channels keyed at `input`: key k takes clip frame frames[k] (so a character may
// hold its first or last pose on a longer timeline). The root's translation always; every
// other joint's translation when it has a track; rotations of the joints that move, with
// their sign continuous from key to key.
void addCharacterChannels(tinygltf::Animation& anim, GltfPacker& pack, int input, const Skeleton& s, const MotionClip& clip,
                          int first_joint, const std::vector<int>& frames);

// The model as a .glb (binary) or as .gltf JSON with its buffer in a .bin named after
// `file_name` (beside it); and the bytes written atomically to `path`, the .bin first, so a
// reader never meets a new .gltf without its buffer.
// tinygltf's serialisation of `m` (embedded buffers for .gltf JSON, or a GLB), checked: a stream
// that failed on the way (out of memory: std::ostringstream swallows std::bad_alloc and stops
// growing, at a power of two) or a GLB whose bytes are not the length its header gives throws
// OutputError naming `shown_path`, never returns a truncated file.
std::string checkedTinygltfBytes(tinygltf::TinyGLTF& writer, tinygltf::Model& m, bool binary, const std::string& shown_path);

GltfBytes serialiseModel(tinygltf::Model& m, const std::string& file_name, bool binary);
void writeGltfBytes(const GltfBytes& bytes, const std::string& path, bool binary);

// A material with the metallic-roughness factors, its index.
int addMaterial(tinygltf::Model& m, const std::string& name, glm::vec4 colour, double metallic, double roughness);

}  // namespace kine::formats::detail
