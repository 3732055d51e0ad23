#include "tools/rig_file.h"

#include <stdexcept>

#include "formats/detail/json_text.h"
#include "formats/gltf.h"
#include "formats/input_error.h"

namespace kine::cli {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Rig loadRig(const std::string& path, bool wantMotion) {
  if (endsWith(path, ".bvh")) {
    const formats::BvhParseResult r = formats::parseBvh(formats::detail::readText(path), path);
    if (!r.ok) throw formats::InputError(r.error);
    formats::BvhAnimation a = formats::toAnimation(r.file);
    return Rig{std::move(a.skeleton), std::move(a.clip), r.file, 0.01, true};
  }
  if (endsWith(path, ".gltf") || endsWith(path, ".glb")) {
    formats::GltfAnimation a = formats::readGltf(path);
    if (wantMotion && !a.animated) throw formats::InputError(path + ": expected an animation to retarget, found none");
    return Rig{std::move(a.skeleton), std::move(a.clip), std::nullopt, 1.0, a.animated};
  }
  throw std::invalid_argument("expected a .bvh, .gltf or .glb file, got '" + path + "'");
}

}  // namespace kine::cli
