#include "tools/character_file.h"

#include <cstdio>
#include <iostream>

#include "formats/bvh.h"
#include "formats/character_json.h"
#include "formats/input_error.h"
#include "kine/rig/body_measure.h"
#include "kine/rig/roles.h"

namespace kine::cli {

BipedOptions loadCharacter(const std::string& path, const RigOptions& rigOptions, float height, std::vector<std::string>* notes) {
  if (endsWith(path, ".json")) return formats::readBipedJson(path);
  if (!endsWith(path, ".bvh") && !endsWith(path, ".gltf") && !endsWith(path, ".glb")) {
    throw std::invalid_argument("--character: expected a Biped .json, a .bvh, .gltf or .glb, got '" + path + "'");
  }
  RigOptions metric = rigOptions;
  metric.gltf_units = true;  // a converter's centimetres are measured as such
  const Rig rig = loadRig(path, false, metric);
  const auto note = [&](const std::string& text) {
    if (notes) notes->push_back(path + ": " + text);
    else std::cerr << path << ": " << text << "\n";
  };
  for (const std::string& n : rig.notes) note(n);
  try {
    BipedOptions o = bipedLike(rig.skeleton, mapRoles(rig.skeleton));
    if (o.height < formats::kPlausibleHeightMin || o.height > formats::kPlausibleHeightMax) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "a %.2f m tall rig is not a human height (%.1f to %.1f m): learning on it scaled to %.2f m (--height)",
                    o.height, formats::kPlausibleHeightMin, formats::kPlausibleHeightMax, height);
      note(buf);
      o.height = height;
    }
    return o;
  } catch (const std::invalid_argument& e) {
    throw formats::InputError(path + ": " + e.what());
  }
}

}  // namespace kine::cli
