// `kine skeleton`: the Biped as a tree or as JSON.
#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "formats/skeleton_json.h"
#include "kine/biped.h"
#include "tools/commands.h"

namespace kine::cli {

namespace {

std::string fixed(float v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, std::fabs(v) < 0.5e-3f ? 0.0f : v);
  return buf;
}

// Degrees as a user reads them: whole when whole, else one decimal (22.5).
std::string degreesText(float radians) {
  const float d = radians * 180.0f / 3.14159265f;
  return std::fabs(d - std::round(d)) < 0.05f ? fixed(std::round(d), 0) : fixed(d, 1);
}

// Prints the hierarchy with box-drawing branches, each joint's offset and DOF limits.
void printTree(const Skeleton& s, const BipedOptions& o) {
  int boxes = 0;
  for (int j = 0; j < s.jointCount(); ++j) boxes += s.box(j) ? 1 : 0;
  std::cout << "Biped '" << o.root_name << "', height " << fixed(o.height, 2) << " m, " << s.jointCount()
            << " joints, " << s.dofCount() << " DOFs, " << boxes << " body boxes (metres, +Y up, facing +Z)\n";
  std::size_t width = 0;
  std::vector<std::string> labels(s.jointCount());
  std::vector<int> order;  // depth first
  std::function<void(int, const std::string&, bool, bool)> visit = [&](int j, const std::string& indent, bool last,
                                                                       bool root) {
    order.push_back(j);
    labels[j] = root ? s.name(j) : indent + (last ? "`-- " : "|-- ") + s.name(j);
    width = std::max(width, labels[j].size());
    const std::vector<int> kids = s.children(j);
    for (std::size_t k = 0; k < kids.size(); ++k) {
      visit(kids[k], root ? "" : indent + (last ? "    " : "|   "), k + 1 == kids.size(), false);
    }
  };
  visit(0, "", true, true);
  for (int j : order) {
    const glm::vec3& p = s.restOffset(j);
    std::string line = labels[j];
    line.resize(width + 2, ' ');
    line += "(" + fixed(p.x) + ", " + fixed(p.y) + ", " + fixed(p.z) + ")";
    std::string dofs;
    for (const Dof& d : s.dofs(j)) {
      if (!dofs.empty()) dofs += ", ";
      dofs += d.name + " " + degreesText(d.min_radians) + ".." + degreesText(d.max_radians);
    }
    if (!dofs.empty()) line += "  " + dofs;
    std::cout << line << "\n";
  }
}

}  // namespace

Runner addSkeletonCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("skeleton", "Print the Biped skeleton as a tree, or as JSON");
  auto options = std::make_shared<BipedOptions>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--height", options->height, "Height in metres, 0.5 to 3")
      ->check([](const std::string& v) -> std::string {
        try {
          std::size_t used = 0;
          const float h = std::stof(v, &used);
          if (used == v.size() && h >= 0.5f && h <= 3.0f) return "";
        } catch (const std::exception&) {
        }
        return "expected a height in metres from 0.5 to 3, got " + v;
      })
      ->capture_default_str();
  cmd->add_option("--spine-links", options->spine_links, "Spine links, 1-4")->check(integerIn(1, 4))->capture_default_str();
  cmd->add_option("--neck-links", options->neck_links, "Neck links, 1-4")->check(integerIn(1, 4))->capture_default_str();
  cmd->add_option("--fingers", options->fingers, "Fingers per hand, 0-5")->check(integerIn(0, 5))->capture_default_str();
  cmd->add_option("--finger-links", options->finger_links, "Links per finger, 1-3")->check(integerIn(1, 3))->capture_default_str();
  cmd->add_option("--toes", options->toes, "Toes per foot, 0-5")->check(integerIn(0, 5))->capture_default_str();
  cmd->add_option("--toe-links", options->toe_links, "Links per toe, 1-3")->check(integerIn(1, 3))->capture_default_str();
  cmd->add_option("--root-name", options->root_name, "Root name without spaces (Bip01, Bip001)")->capture_default_str();
  cmd->add_flag("--json", *json, "Print JSON instead of a tree");
  return [options, json]() {
    const Skeleton skeleton = makeBiped(*options);
    if (*json) {
      std::cout << formats::skeletonToJson(skeleton, options->height).dump(2) << "\n";
    } else {
      printTree(skeleton, *options);
    }
    return kExitOk;
  };
}

}  // namespace kine::cli
