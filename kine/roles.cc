#include "kine/roles.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace kine {

namespace {

const char* baseName(Role r) {
  switch (r) {
    case Role::kHips: return "hips";
    case Role::kSpine: return "spine";
    case Role::kNeck: return "neck";
    case Role::kHead: return "head";
    case Role::kClavicle: return "clavicle";
    case Role::kUpperArm: return "upper arm";
    case Role::kForearm: return "forearm";
    case Role::kHand: return "hand";
    case Role::kThigh: return "thigh";
    case Role::kCalf: return "calf";
    case Role::kFoot: return "foot";
    case Role::kToe: return "toe";
  }
  return "?";
}

bool separator(char c) { return c == ' ' || c == '_' || c == '-' || c == '.' || c == ':'; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The name without namespaces (mixamorig:), Biped root prefixes (Bip01, Bip001) and the side,
// lowercased with separators removed; the side separately.
std::pair<std::string, RoleSide> normalise(const std::string& name) {
  std::string s = name;
  const std::size_t colon = s.find_last_of(':');
  if (colon != std::string::npos) s = s.substr(colon + 1);
  {
    const std::string l = lower(s);
    if (l.rfind("bip", 0) == 0) {
      std::size_t k = 3;
      while (k < l.size() && std::isdigit(static_cast<unsigned char>(l[k]))) ++k;
      if (k > 3) s = s.substr(k);
    }
  }
  while (!s.empty() && separator(s.front())) s.erase(s.begin());
  RoleSide side = RoleSide::kCenter;
  auto take = [&](std::size_t n, RoleSide sd) {
    side = sd;
    s = s.substr(n);
  };
  const std::string l = lower(s);
  if (l.rfind("left", 0) == 0) take(4, RoleSide::kLeft);
  else if (l.rfind("right", 0) == 0) take(5, RoleSide::kRight);
  else if (s.size() > 1 && (s[0] == 'L' || s[0] == 'l' || s[0] == 'R' || s[0] == 'r') &&
           (separator(s[1]) || (std::isupper(static_cast<unsigned char>(s[1])) && std::isupper(static_cast<unsigned char>(s[0]))) ||
            (std::islower(static_cast<unsigned char>(s[0])) && l.size() > 1 &&
             (l.rfind("lhumerus", 0) == 0 || l.rfind("rhumerus", 0) == 0 || l.rfind("lradius", 0) == 0 || l.rfind("rradius", 0) == 0 ||
              l.rfind("lfemur", 0) == 0 || l.rfind("rfemur", 0) == 0 || l.rfind("ltibia", 0) == 0 || l.rfind("rtibia", 0) == 0 ||
              l.rfind("lclavicle", 0) == 0 || l.rfind("rclavicle", 0) == 0 || l.rfind("lhand", 0) == 0 || l.rfind("rhand", 0) == 0 ||
              l.rfind("lfoot", 0) == 0 || l.rfind("rfoot", 0) == 0 || l.rfind("ltoes", 0) == 0 || l.rfind("rtoes", 0) == 0)))) {
    take(1, std::tolower(static_cast<unsigned char>(s[0])) == 'l' ? RoleSide::kLeft : RoleSide::kRight);
  }
  // Suffix sides: upperarm.L, UpperArm_R, thigh_l.
  if (side == RoleSide::kCenter && s.size() > 2 && separator(s[s.size() - 2])) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(s.back())));
    if (c == 'l' || c == 'r') {
      side = c == 'l' ? RoleSide::kLeft : RoleSide::kRight;
      s = s.substr(0, s.size() - 2);
    }
  }
  std::string out;
  for (char c : s) {
    if (!separator(c)) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return {out, side};
}

// Role of a normalised name; `csFamily`: LeftShoulder is the upper arm (there is a collar).
std::optional<Role> roleOf(const std::string& n, RoleSide side, bool csFamily) {
  auto starts = [&](const char* p) { return n.rfind(p, 0) == 0; };
  auto digitsAfter = [&](std::size_t k) { return n.find_first_not_of("0123456789", k) == std::string::npos; };
  if (side == RoleSide::kCenter) {
    if (n == "hips" || n == "pelvis" || n == "hip") return Role::kHips;
    if ((starts("spine") && digitsAfter(5)) || (starts("chest") && digitsAfter(5)) || n == "lowerback" || n == "upperback" ||
        n == "torso" || n == "abdomen" || n == "thorax")
      return Role::kSpine;
    if ((starts("neck") && digitsAfter(4)) || n == "lowerneck" || n == "upperneck") return Role::kNeck;
    if (n == "head") return Role::kHead;
    return std::nullopt;
  }
  if (n == "clavicle" || n == "collar") return Role::kClavicle;
  if (n == "shoulder") return csFamily ? Role::kUpperArm : Role::kClavicle;
  if (n == "upperarm" || n == "arm" || n == "humerus") return Role::kUpperArm;
  if (n == "forearm" || n == "elbow" || n == "lowerarm" || n == "radius") return Role::kForearm;
  if (n == "hand" || n == "wrist") return Role::kHand;
  if (n == "thigh" || n == "upleg" || n == "upperleg" || n == "hip" || n == "femur") return Role::kThigh;
  if (n == "calf" || n == "leg" || n == "lowerleg" || n == "knee" || n == "shin" || n == "tibia") return Role::kCalf;
  if (n == "foot" || n == "ankle") return Role::kFoot;
  if (n == "toe" || n == "toe0" || n == "toebase" || n == "toes" || n == "ball") return Role::kToe;
  return std::nullopt;
}

int depthOf(const Skeleton& s, int j) {
  int d = 0;
  for (int p = s.parent(j); p >= 0; p = s.parent(p)) ++d;
  return d;
}

}  // namespace

std::string roleName(const RoleKey& k) {
  std::string base = baseName(k.role);
  if (k.role == Role::kSpine || k.role == Role::kNeck) base += " " + std::to_string(k.index + 1);
  if (k.side == RoleSide::kLeft) return "left " + base;
  if (k.side == RoleSide::kRight) return "right " + base;
  return base;
}

RoleKey parseRole(const std::string& name) {
  std::string n = lower(name);
  RoleKey k;
  if (n.rfind("left ", 0) == 0) {
    k.side = RoleSide::kLeft;
    n = n.substr(5);
  } else if (n.rfind("right ", 0) == 0) {
    k.side = RoleSide::kRight;
    n = n.substr(6);
  }
  for (int r = 0; r <= static_cast<int>(Role::kToe); ++r) {
    const std::string base = baseName(static_cast<Role>(r));
    const bool chain = static_cast<Role>(r) == Role::kSpine || static_cast<Role>(r) == Role::kNeck;
    if (chain && n.rfind(base + " ", 0) == 0) {
      try {
        k.index = std::stoi(n.substr(base.size() + 1)) - 1;
      } catch (const std::exception&) {
        break;
      }
      if (k.index < 0) break;
      k.role = static_cast<Role>(r);
      return k;
    }
    if (n == base) {
      const bool sided = r >= static_cast<int>(Role::kClavicle);
      if (sided != (k.side != RoleSide::kCenter)) break;
      k.role = static_cast<Role>(r);
      return k;
    }
  }
  throw std::invalid_argument("role: expected hips, spine N, neck N, head, or left/right clavicle, upper arm, forearm, hand, "
                              "thigh, calf, foot, toe; got '" + name + "'");
}

int RoleMap::joint(const RoleKey& key) const {
  for (std::size_t j = 0; j < role_of_joint.size(); ++j) {
    if (role_of_joint[j] && *role_of_joint[j] == key) return static_cast<int>(j);
  }
  return -1;
}

int RoleMap::chainLength(Role role) const {
  int n = 0;
  for (const auto& r : role_of_joint) n += r && r->role == role;
  return n;
}

RoleMap mapRoles(const Skeleton& s, const std::vector<std::pair<std::string, std::string>>& overrides) {
  RoleMap m;
  m.role_of_joint.assign(s.jointCount(), std::nullopt);
  // Character Studio's vocabulary has collars; then its LeftShoulder is the upper arm.
  bool csFamily = false;
  for (int j = 0; j < s.jointCount(); ++j) csFamily = csFamily || normalise(s.name(j)).first == "collar";

  std::vector<std::optional<Role>> found(s.jointCount());
  std::vector<RoleSide> sides(s.jointCount(), RoleSide::kCenter);
  std::vector<bool> overridden(s.jointCount(), false);
  std::string missing;
  for (const auto& [jointName, roleText] : overrides) {
    const int j = s.find(jointName);
    if (j < 0) {
      missing += (missing.empty() ? "" : ", ") + ("'" + jointName + "'");
      continue;
    }
    const RoleKey k = parseRole(roleText);
    m.role_of_joint[j] = k;
    overridden[j] = true;
  }
  if (!missing.empty()) throw std::invalid_argument("mapping file names joints the skeleton does not have: " + missing);
  for (int j = 0; j < s.jointCount(); ++j) {
    if (overridden[j]) continue;
    const auto [n, side] = normalise(s.name(j));
    found[j] = roleOf(n, side, csFamily);
    sides[j] = side;
  }
  // One joint per role (the shallowest); chains numbered from the hips up.
  std::map<std::pair<int, int>, std::vector<int>> byRole;  // (role, side) -> joints
  for (int j = 0; j < s.jointCount(); ++j) {
    if (found[j]) byRole[{static_cast<int>(*found[j]), static_cast<int>(sides[j])}].push_back(j);
  }
  for (auto& [key, joints] : byRole) {
    std::stable_sort(joints.begin(), joints.end(), [&](int a, int b) { return depthOf(s, a) < depthOf(s, b); });
    const Role role = static_cast<Role>(key.first);
    const bool chain = role == Role::kSpine || role == Role::kNeck;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (!chain && k > 0) break;
      RoleKey rk{role, static_cast<RoleSide>(key.second), chain ? static_cast<int>(k) : 0};
      if (m.joint(rk) >= 0) continue;  // an override already holds it
      m.role_of_joint[joints[k]] = rk;
    }
  }
  for (int j = 0; j < s.jointCount(); ++j) {
    if (!m.role_of_joint[j]) m.left_over.push_back(j);
  }
  return m;
}

void requireBodyRoles(const Skeleton& s, const RoleMap& m) {
  std::vector<RoleKey> needed{{Role::kHips}, {Role::kSpine}};
  for (const RoleSide side : {RoleSide::kLeft, RoleSide::kRight}) {
    for (const Role r : {Role::kUpperArm, Role::kForearm, Role::kHand, Role::kThigh, Role::kCalf, Role::kFoot}) needed.push_back({r, side});
  }
  std::string missing;
  for (const RoleKey& k : needed) {
    if (m.joint(k) < 0) missing += (missing.empty() ? "" : ", ") + roleName(k);
  }
  if (missing.empty()) return;
  std::string seen;
  for (int j = 0; j < s.jointCount(); ++j) seen += (j ? ", " : "") + s.name(j);
  throw std::invalid_argument("skeleton is missing roles the action needs: " + missing + " (joints seen: " + seen + ")");
}

}  // namespace kine
