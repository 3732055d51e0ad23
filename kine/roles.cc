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
std::pair<std::string, Side> normalise(const std::string& name) {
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
  Side side = Side::kCenter;
  auto take = [&](std::size_t n, Side sd) {
    side = sd;
    s = s.substr(n);
  };
  const std::string l = lower(s);
  if (l.rfind("left", 0) == 0) take(4, Side::kLeft);
  else if (l.rfind("right", 0) == 0) take(5, Side::kRight);
  else if (s.size() > 1 && (s[0] == 'L' || s[0] == 'l' || s[0] == 'R' || s[0] == 'r') &&
           (separator(s[1]) || (std::isupper(static_cast<unsigned char>(s[1])) && std::isupper(static_cast<unsigned char>(s[0]))) ||
            (std::islower(static_cast<unsigned char>(s[0])) && l.size() > 1 &&
             (l.rfind("lhumerus", 0) == 0 || l.rfind("rhumerus", 0) == 0 || l.rfind("lradius", 0) == 0 || l.rfind("rradius", 0) == 0 ||
              l.rfind("lfemur", 0) == 0 || l.rfind("rfemur", 0) == 0 || l.rfind("ltibia", 0) == 0 || l.rfind("rtibia", 0) == 0 ||
              l.rfind("lclavicle", 0) == 0 || l.rfind("rclavicle", 0) == 0 || l.rfind("lhand", 0) == 0 || l.rfind("rhand", 0) == 0 ||
              l.rfind("lfoot", 0) == 0 || l.rfind("rfoot", 0) == 0 || l.rfind("ltoes", 0) == 0 || l.rfind("rtoes", 0) == 0)))) {
    take(1, std::tolower(static_cast<unsigned char>(s[0])) == 'l' ? Side::kLeft : Side::kRight);
  }
  // Suffix sides: upperarm.L, UpperArm_R, thigh_l.
  if (side == Side::kCenter && s.size() > 2 && separator(s[s.size() - 2])) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(s.back())));
    if (c == 'l' || c == 'r') {
      side = c == 'l' ? Side::kLeft : Side::kRight;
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
std::optional<Role> roleOf(const std::string& n, Side side, bool csFamily) {
  auto starts = [&](const char* p) { return n.rfind(p, 0) == 0; };
  auto digitsAfter = [&](std::size_t k) { return n.find_first_not_of("0123456789", k) == std::string::npos; };
  if (side == Side::kCenter) {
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

int descendants(const Skeleton& s, int j) {
  int n = 0;
  for (int k = j + 1; k < s.jointCount(); ++k) {
    for (int p = s.parent(k); p >= 0; p = s.parent(p)) {
      if (p == j) {
        ++n;
        break;
      }
    }
  }
  return n;
}

// The child of `j` that continues its chain: the only one without a role, or the one without a
// role that parents the most joints (first in index order on a tie); -1 when none.
int continuation(const Skeleton& s, const std::vector<std::optional<RoleKey>>& roles, int j) {
  int best = -1, most = -1;
  for (int c : s.children(j)) {
    if (roles[c]) continue;
    const int d = descendants(s, c);
    if (d > most) {
      best = c;
      most = d;
    }
  }
  return best;
}

void inferByStructure(const Skeleton& s, RoleMap& m) {
  auto give = [&](int j, RoleKey k) {
    if (j < 0 || m.role_of_joint[j] || m.joint(k) >= 0) return;
    m.role_of_joint[j] = k;
    m.by_structure[j] = true;
  };
  for (const Side side : {Side::kLeft, Side::kRight}) {
    // A thigh from a calf found by name.
    if (m.joint(Role::kThigh, side) < 0 && m.joint(Role::kCalf, side) >= 0) give(s.parent(m.joint(Role::kCalf, side)), {Role::kThigh, side, 0});
    // Down each limb: every missing link is the continuation of the one above it.
    const Role arm[] = {Role::kClavicle, Role::kUpperArm, Role::kForearm, Role::kHand};
    const Role leg[] = {Role::kThigh, Role::kCalf, Role::kFoot, Role::kToe};
    for (const auto* chain : {arm, leg}) {
      for (int k = 0; k + 1 < 4; ++k) {
        const int above = m.joint(chain[k], side);
        if (above < 0 || m.joint(chain[k + 1], side) >= 0) continue;
        // A clavicle's continuation is only an upper arm when the clavicle is the arm's start.
        give(continuation(s, m.role_of_joint, above), {chain[k + 1], side, 0});
      }
    }
  }
  // Hips: where both thighs meet.
  if (m.joint(Role::kHips) < 0) {
    const int l = m.joint(Role::kThigh, Side::kLeft), r = m.joint(Role::kThigh, Side::kRight);
    if (l >= 0 && r >= 0) {
      for (int p = s.parent(l); p >= 0; p = s.parent(p)) {
        bool common = false;
        for (int q = s.parent(r); q >= 0 && !common; q = s.parent(q)) common = q == p;
        if (common) {
          give(p, {Role::kHips, Side::kCenter, 0});
          break;
        }
      }
    }
  }
  // A spine: the hips' child that leads to both upper arms.
  if (m.joint(Role::kSpine) < 0 && m.joint(Role::kHips) >= 0) {
    const int l = m.joint(Role::kUpperArm, Side::kLeft), r = m.joint(Role::kUpperArm, Side::kRight);
    for (int c : s.children(m.joint(Role::kHips))) {
      bool toL = false, toR = false;
      for (int p = l; p >= 0 && !toL; p = s.parent(p)) toL = p == c;
      for (int p = r; p >= 0 && !toR; p = s.parent(p)) toR = p == c;
      if (l >= 0 && r >= 0 && toL && toR) give(c, {Role::kSpine, Side::kCenter, 0});
    }
  }
  // Head: the continuation of the last neck link, else of the last spine link.
  if (m.joint(Role::kHead) < 0) {
    const int necks = m.chainLength(Role::kNeck), spines = m.chainLength(Role::kSpine);
    const int top = necks > 0 ? m.joint(Role::kNeck, Side::kCenter, necks - 1)
                              : spines > 0 ? m.joint(Role::kSpine, Side::kCenter, spines - 1) : -1;
    if (top >= 0) give(continuation(s, m.role_of_joint, top), {Role::kHead, Side::kCenter, 0});
  }
}

}  // namespace

std::string roleName(const RoleKey& k) {
  std::string base = baseName(k.role);
  if (k.role == Role::kSpine || k.role == Role::kNeck) base += " " + std::to_string(k.index + 1);
  if (k.side == Side::kLeft) return "left " + base;
  if (k.side == Side::kRight) return "right " + base;
  return base;
}

RoleKey parseRole(const std::string& name) {
  std::string n = lower(name);
  RoleKey k;
  if (n.rfind("left ", 0) == 0) {
    k.side = Side::kLeft;
    n = n.substr(5);
  } else if (n.rfind("right ", 0) == 0) {
    k.side = Side::kRight;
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
      if (sided != (k.side != Side::kCenter)) break;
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
  std::vector<Side> sides(s.jointCount(), Side::kCenter);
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
      RoleKey rk{role, static_cast<Side>(key.second), chain ? static_cast<int>(k) : 0};
      if (m.joint(rk) >= 0) continue;  // an override already holds it
      m.role_of_joint[joints[k]] = rk;
    }
  }
  m.by_structure.assign(s.jointCount(), false);
  inferByStructure(s, m);
  for (int j = 0; j < s.jointCount(); ++j) {
    if (!m.role_of_joint[j]) m.left_over.push_back(j);
  }
  return m;
}

void requireBodyRoles(const Skeleton& s, const RoleMap& m) {
  std::vector<RoleKey> needed{{Role::kHips}, {Role::kSpine}};
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (const Role r : {Role::kUpperArm, Role::kForearm, Role::kHand, Role::kThigh, Role::kCalf, Role::kFoot}) needed.push_back({r, side});
  }
  // The role above each one in its chain, to list the candidates seen for a missing one.
  auto above = [&](const RoleKey& k) -> int {
    switch (k.role) {
      case Role::kForearm: return m.joint(Role::kUpperArm, k.side);
      case Role::kHand: return m.joint(Role::kForearm, k.side);
      case Role::kCalf: return m.joint(Role::kThigh, k.side);
      case Role::kFoot: return m.joint(Role::kCalf, k.side);
      case Role::kSpine: return m.joint(Role::kHips);
      default: return -1;
    }
  };
  std::string missing;
  for (const RoleKey& k : needed) {
    if (m.joint(k) >= 0) continue;
    missing += (missing.empty() ? "" : ", ") + roleName(k);
    const int a = above(k);
    if (a < 0) continue;
    std::string kids;
    for (int c : s.children(a)) kids += (kids.empty() ? "" : ", ") + s.name(c);
    missing += " (below " + s.name(a) + ": " + (kids.empty() ? std::string("no joints") : kids) + ")";
  }
  if (missing.empty()) return;
  std::string seen;
  for (int j = 0; j < s.jointCount(); ++j) seen += (j ? ", " : "") + s.name(j);
  throw std::invalid_argument("skeleton is missing roles the action needs: " + missing + " (joints seen: " + seen + ")");
}

}  // namespace kine
