#include "formats/detail/gltf_anim.h"

#include <algorithm>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/detail/gltf_model.h"

namespace kine::formats::detail {

glm::dvec4 evaluate(const Keyed& k, double t) {
  const int w = k.width;
  const std::size_t n = k.times.size();
  const bool cubic = k.interpolation == 2;
  auto value = [&](std::size_t key) {
    const float* v = k.values.data() + (cubic ? (3 * key + 1) : key) * w;
    glm::dvec4 out(0.0);
    for (int c = 0; c < w; ++c) out[c] = v[c];
    return out;
  };
  // Compared in float, as the keys are: a double just below the last key can round onto it.
  const float tf = static_cast<float>(t);
  if (n == 1 || tf <= k.times.front()) return value(0);
  if (tf >= k.times.back()) return value(n - 1);
  const std::size_t found = static_cast<std::size_t>(std::upper_bound(k.times.begin(), k.times.end(), tf) - k.times.begin());
  const std::size_t hi = std::clamp<std::size_t>(found, 1, n - 1);
  const std::size_t lo = hi - 1;
  const double span = static_cast<double>(k.times[hi]) - k.times[lo];
  const double u = span > 0 ? std::clamp((t - k.times[lo]) / span, 0.0, 1.0) : 0.0;
  if (k.interpolation == 1) return value(lo);
  const glm::dvec4 a = value(lo), b = value(hi);
  if (cubic) {
    auto tangent = [&](std::size_t key, int which) {  // 0 in, 2 out
      const float* v = k.values.data() + (3 * key + which) * w;
      glm::dvec4 out(0.0);
      for (int c = 0; c < w; ++c) out[c] = v[c];
      return out;
    };
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * a + (u3 - 2 * u2 + u) * span * tangent(lo, 2) + (-2 * u3 + 3 * u2) * b + (u3 - u2) * span * tangent(hi, 0);
  }
  if (k.path == 1) {
    glm::dquat qa(a.w, a.x, a.y, a.z), qb(b.w, b.x, b.y, b.z);
    const glm::dquat q = glm::slerp(qa, qb, u);
    return glm::dvec4(q.x, q.y, q.z, q.w);
  }
  return a + (b - a) * u;
}

int chosenAnimation(const GltfReader& r, int index, const std::string& name) {
  const tinygltf::Model& m = r.model();
  int animationIndex = index;
  if (!name.empty()) {
    animationIndex = -1;
    std::string names;
    for (std::size_t a = 0; a < m.animations.size(); ++a) {
      if (m.animations[a].name == name && animationIndex < 0) animationIndex = static_cast<int>(a);
      names += (a ? ", '" : "'") + m.animations[a].name + "'";
    }
    if (animationIndex < 0) {
      r.fail("--animation: expected the name of one of its animations (" + (names.empty() ? std::string("it has none") : names) + "), found '" + name + "'");
    }
  }
  if (m.animations.empty()) return -1;
  if (animationIndex < 0 || animationIndex >= static_cast<int>(m.animations.size())) {
    r.fail("--animation: expected an index from 0 to " + std::to_string(m.animations.size() - 1) + ", found " + std::to_string(animationIndex));
  }
  return animationIndex;
}

std::vector<Keyed> readChannels(const GltfReader& r, int animationIndex, const std::vector<bool>& relevant) {
  const tinygltf::Model& m = r.model();
  const int nodeCount = static_cast<int>(m.nodes.size());
  std::vector<Keyed> keyed;
  const tinygltf::Animation& anim = m.animations.at(static_cast<std::size_t>(animationIndex));
  const std::string where = "animation " + std::to_string(animationIndex);
  for (std::size_t c = 0; c < anim.channels.size(); ++c) {
    const tinygltf::AnimationChannel& ch = anim.channels[c];
    const std::string name = where + " channel " + std::to_string(c);
    if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size())) {
      r.fail("expected a sampler index below " + std::to_string(anim.samplers.size()) + " in " + name + ", found " + std::to_string(ch.sampler));
    }
    if (ch.target_node >= nodeCount) r.fail("expected a target node below " + std::to_string(nodeCount) + " in " + name + ", found " + std::to_string(ch.target_node));
    if (ch.target_node < 0) continue;  // targets something an extension defines
    int pathKind = -1;
    if (ch.target_path == "translation") pathKind = 0;
    else if (ch.target_path == "rotation") pathKind = 1;
    else if (ch.target_path == "scale") pathKind = 2;
    else if (ch.target_path == "weights") continue;
    else r.fail("expected a target path translation, rotation, scale or weights in " + name + ", found '" + ch.target_path + "'");
    if (!relevant.empty() && !relevant[ch.target_node]) continue;
    if (m.nodes[ch.target_node].matrix.size() == 16) r.fail("expected an animated node without a matrix (glTF 2.0, 3.7.2.1), found node " + std::to_string(ch.target_node) + " with one");
    const tinygltf::AnimationSampler& sm = anim.samplers[ch.sampler];
    Keyed k;
    k.node = ch.target_node;
    k.path = pathKind;
    k.width = pathKind == 1 ? 4 : 3;
    if (sm.interpolation.empty() || sm.interpolation == "LINEAR") k.interpolation = 0;
    else if (sm.interpolation == "STEP") k.interpolation = 1;
    else if (sm.interpolation == "CUBICSPLINE") k.interpolation = 2;
    else r.fail("expected LINEAR, STEP or CUBICSPLINE in " + where + " sampler " + std::to_string(ch.sampler) + ", found '" + sm.interpolation + "'");
    k.times = r.floats(sm.input, 1, where + " sampler " + std::to_string(ch.sampler) + " times");
    k.values = r.floats(sm.output, k.width, where + " sampler " + std::to_string(ch.sampler) + " values");
    if (k.times.empty()) r.fail("expected at least one key time in " + where + " sampler " + std::to_string(ch.sampler) + ", found none");
    for (std::size_t t = 1; t < k.times.size(); ++t) {
      if (!(k.times[t] >= k.times[t - 1])) {
        r.fail("expected increasing key times in " + where + " sampler " + std::to_string(ch.sampler) + ", found " + std::to_string(k.times[t]) +
               " after " + std::to_string(k.times[t - 1]));
      }
    }
    const std::size_t wanted = k.times.size() * (k.interpolation == 2 ? 3 : 1) * static_cast<std::size_t>(k.width);
    if (k.values.size() != wanted) {
      r.fail("expected " + std::to_string(wanted / k.width) + " values for the " + std::to_string(k.times.size()) + " key times in " + where +
             " sampler " + std::to_string(ch.sampler) + ", found " + std::to_string(k.values.size() / k.width));
    }
    keyed.push_back(std::move(k));
  }
  return keyed;
}

NodeAnimator::NodeAnimator(const tinygltf::Model& m, std::vector<Keyed> channels) : channels_(std::move(channels)) {
  std::vector<int> slotOfNode(m.nodes.size(), -1);
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Keyed& k = channels_[i];
    if (slotOfNode[k.node] < 0) {
      const tinygltf::Node& n = m.nodes[k.node];
      Trs trs;
      trs.t = n.translation.size() == 3 ? glm::dvec3(n.translation[0], n.translation[1], n.translation[2]) : glm::dvec3(0.0);
      trs.r = n.rotation.size() == 4 ? glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]) : glm::dquat(1, 0, 0, 0);
      trs.s = n.scale.size() == 3 ? glm::dvec3(n.scale[0], n.scale[1], n.scale[2]) : glm::dvec3(1.0);
      slotOfNode[k.node] = static_cast<int>(nodes_.size());
      nodes_.push_back(k.node);
      rest_.push_back(trs);
    }
    slot_.push_back(slotOfNode[k.node]);
    start_ = i == 0 ? k.times.front() : std::min<double>(start_, k.times.front());
    end_ = i == 0 ? k.times.back() : std::max<double>(end_, k.times.back());
  }
}

void NodeAnimator::localsAt(double t, const std::vector<glm::dmat4>& static_local, std::vector<glm::dmat4>& local, std::vector<Trs>& scratch) const {
  local = static_local;
  scratch = rest_;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Keyed& k = channels_[i];
    Trs& trs = scratch[slot_[i]];
    const glm::dvec4 v = evaluate(k, t);
    if (k.path == 0) trs.t = glm::dvec3(v);
    else if (k.path == 1) trs.r = glm::dquat(v.w, v.x, v.y, v.z);
    else trs.s = glm::dvec3(v);
  }
  for (std::size_t s = 0; s < nodes_.size(); ++s) local[nodes_[s]] = trsMatrix(scratch[s].t, scratch[s].r, scratch[s].s);
}

}  // namespace kine::formats::detail
