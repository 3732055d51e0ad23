// glTF animation channels, checked and evaluated as the spec says, shared by the glTF readers
// (gltf_read.cc samples them into a clip, gltf_pose.cc poses meshes at any time): LINEAR
// (slerp for rotations), STEP and CUBICSPLINE samplers; translation, rotation and scale
// channels replacing their part of the node's TRS. Internal to formats/.
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "formats/detail/gltf_access.h"

namespace kine::formats::detail {

struct Keyed {
  int node = -1;
  int path = 0;  // 0 translation, 1 rotation, 2 scale
  int interpolation = 0;  // 0 linear, 1 step, 2 cubic spline
  std::vector<float> times, values;
  int width = 3;
};

// A keyed channel's value at time t (clamped to its keys): xyz, or a quaternion's xyzw.
glm::dvec4 evaluate(const Keyed& k, double t);

// The animation asked for (`name` non-empty: the first with that name, else `index`), or -1
// when the file has none. A name the file lacks, or an index out of range, is an InputError
// listing what it has.
int chosenAnimation(const GltfReader& reader, int index, const std::string& name);

// The channels of animation `animation` on nodes with relevant[node] true (every node when
// `relevant` is empty), checked: samplers, targets, paths, increasing key times, value counts.
// Channels on morph weights or on no node are skipped.
std::vector<Keyed> readChannels(const GltfReader& reader, int animation, const std::vector<bool>& relevant = {});

// Nodes' local matrices at a time: the static locals with each animated node's TRS (from the
// node, each channel replacing its part; a later channel on the same part wins).
class NodeAnimator {
 public:
  NodeAnimator() = default;
  NodeAnimator(const tinygltf::Model& model, std::vector<Keyed> channels);

  bool animated() const { return !channels_.empty(); }
  const std::vector<Keyed>& channels() const { return channels_; }
  // First key time and last key time over every channel (0, 0 without channels).
  double startTime() const { return start_; }
  double endTime() const { return end_; }
  // `local` (sized like the static locals) gets the static locals with animated nodes
  // replaced at time t; `scratch` is working space (no allocation once it has grown).
  struct Trs {
    glm::dvec3 t;
    glm::dquat r;
    glm::dvec3 s;
  };
  void localsAt(double t, const std::vector<glm::dmat4>& static_local, std::vector<glm::dmat4>& local, std::vector<Trs>& scratch) const;

 private:
  std::vector<Keyed> channels_;
  std::vector<int> nodes_;       // each animated node once, in order of first channel
  std::vector<Trs> rest_;        // each animated node's own TRS
  std::vector<int> slot_;        // per channel: its node's place in nodes_
  double start_ = 0, end_ = 0;
};

}  // namespace kine::formats::detail
