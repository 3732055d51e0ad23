#include "kine/rig/roles.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "kine/fk.h"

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
  // Family prefixes: Rigify's deform bones (DEF-upper_arm.L), VRM/VRoid (J_Bip_L_UpperArm,
  // J_Bip_C_Hips: C is the centre) and the b_ family (b_l_arm).
  {
    const std::string l = lower(s);
    for (const char* prefix : {"def-", "def_", "j_bip_", "b_"}) {
      const std::size_t n = std::char_traits<char>::length(prefix);
      if (l.size() > n && l.compare(0, n, prefix) == 0) {
        s = s.substr(n);
        break;
      }
    }
    if (l.rfind("j_bip_c_", 0) == 0) s = s.substr(2);  // centre: no side
  }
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
              l.rfind("lfoot", 0) == 0 || l.rfind("rfoot", 0) == 0 || l.rfind("ltoes", 0) == 0 || l.rfind("rtoes", 0) == 0 ||
              // Daz Genesis: lCollar, lShldrBend, lForearmBend, lThighBend, lShin, lToe, lMetatarsals
              std::isupper(static_cast<unsigned char>(s[1])))))) {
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

// Role of a normalised name; `csFamily`: LeftShoulder is the upper arm (there is a collar);
// `rigify`: Rigify's spine chain, spine (the hips), spine.001 to .003, .004 and .005 (the
// neck), .006 (the head).
std::optional<Role> roleOf(const std::string& n, Side side, bool csFamily, bool rigify) {
  auto starts = [&](const char* p) { return n.rfind(p, 0) == 0; };
  auto digitsAfter = [&](std::size_t k) { return n.find_first_not_of("0123456789", k) == std::string::npos; };
  if (side == Side::kCenter) {
    if (rigify && starts("spine") && digitsAfter(5)) {
      const int link = n.size() > 5 ? std::stoi(n.substr(5, 4)) : 0;
      if (link == 0) return Role::kHips;
      if (link <= 3) return Role::kSpine;
      if (link <= 5) return Role::kNeck;
      if (link == 6) return Role::kHead;
      return std::nullopt;
    }
    if (n == "hips" || n == "pelvis" || n == "hip") return Role::kHips;
    if ((starts("spine") && digitsAfter(5)) || (starts("chest") && digitsAfter(5)) || n == "lowerback" || n == "upperback" ||
        n == "torso" || n == "abdomen" || n == "thorax" || n == "upperchest" || n == "abdomenlower" || n == "abdomenupper" ||
        n == "chestlower" || n == "chestupper")
      return Role::kSpine;
    if ((starts("neck") && digitsAfter(4)) || n == "lowerneck" || n == "upperneck" || n == "necklower" || n == "neckupper") return Role::kNeck;
    if (n == "head") return Role::kHead;
    return std::nullopt;
  }
  if (n == "clavicle" || n == "collar") return Role::kClavicle;
  if (n == "shoulder") return csFamily ? Role::kUpperArm : Role::kClavicle;
  if (n == "upperarm" || n == "arm" || n == "humerus" || n == "shldr" || n == "shldrbend") return Role::kUpperArm;
  if (n == "forearm" || n == "elbow" || n == "lowerarm" || n == "radius" || n == "forearmbend") return Role::kForearm;
  if (n == "hand" || n == "wrist") return Role::kHand;
  if (n == "thigh" || n == "upleg" || n == "upperleg" || n == "hip" || n == "femur" || n == "thighbend") return Role::kThigh;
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

// When the names say nothing (three.js's UUIDs, "joint17"): the body from the rest pose's
// shape, +Y up, as glTF and our BVH readers give it. The feet are the two lowest leaves on two
// legs (their chains meet high above the floor); the hips the joint where they meet. Down each leg the foot is
// the lowest joint reached by a steep segment (a toe leaf lies flat ahead), the calf and thigh
// above it. The character faces where its feet point (ankle to toe, over both feet; +Z when
// neither has a toe), and its left is up x forward (+X when it faces +Z): so a rig facing -Z
// is not mirrored. The hands are the two leaves farthest out on each side above the hips; the
// chest where their chains meet, the spine the links from the hips to it; the head on the
// highest leaf's chain above the chest (the leaf itself when the chain has at most two links,
// else its parent: a head-top end). Along each arm the hand is the first joint that branches
// into several fingers (else the leaf), the forearm and upper arm above it, and a joint between
// the chest and the upper arm the clavicle.
// From `from` (inclusive) up to `to` (exclusive), or empty if `to` is no ancestor.
std::vector<int> pathUp(const Skeleton& s, int from, int to) {
  std::vector<int> path;
  for (int j = from; j >= 0 && j != to; j = s.parent(j)) path.push_back(j);
  if (to >= 0 && (path.empty() || s.parent(path.back()) != to)) return std::vector<int>{};
  std::reverse(path.begin(), path.end());
  return path;
}

int commonAncestor(const Skeleton& s, int a, int b) {
  for (int p = a; p >= 0; p = s.parent(p)) {
    for (int q = b; q >= 0; q = s.parent(q)) {
      if (p == q) return p;
    }
  }
  return -1;
}

// Down a leg (its joints below the hips), the foot's index, or -1.
int footIndex(const Pose& rest, const Skeleton& s, const std::vector<int>& leg) {
  int foot = -1;
  for (std::size_t k = 0; k < leg.size(); ++k) {
    const glm::vec3 d = rest.world[leg[k]].translation - rest.world[s.parent(leg[k])].translation;
    if (std::fabs(d.y) >= std::hypot(d.x, d.z)) foot = static_cast<int>(k);
  }
  return foot;
}

// The body inferByShape found: the hips, the spine's links, the neck and head, the two feet
// (leaves) and the two arms' chains from the chest.
struct ShapeBody {
  int hips = -1;
  std::vector<int> spine, neck_and_head;
  int left_leg = -1, right_leg = -1;
  std::vector<int> left_arm, right_arm;
};

// Gives the body's joints their roles (none that a name gave already).
void giveShapeRoles(const Skeleton& s, const Pose& rest, const ShapeBody& body, RoleMap& m) {
  const int hips = body.hips;
  const std::vector<int>& spine = body.spine;
  const std::vector<int>& neckAndHead = body.neck_and_head;
  const int leftLeg = body.left_leg, rightLeg = body.right_leg;
  const std::vector<int>& leftArm = body.left_arm;
  const std::vector<int>& rightArm = body.right_arm;
  auto give = [&](int j, RoleKey k) {
    if (j < 0 || m.role_of_joint[j] || m.joint(k) >= 0) return;
    m.role_of_joint[j] = k;
    m.by_structure[j] = true;
    m.by_shape[j] = true;
  };
  give(hips, {Role::kHips});
  for (std::size_t k = 0; k < spine.size(); ++k) give(spine[k], {Role::kSpine, Side::kCenter, static_cast<int>(k)});
  if (!neckAndHead.empty()) {
    const std::size_t head = neckAndHead.size() <= 2 ? neckAndHead.size() - 1 : neckAndHead.size() - 2;
    for (std::size_t k = 0; k < head; ++k) give(neckAndHead[k], {Role::kNeck, Side::kCenter, static_cast<int>(k)});
    give(neckAndHead[head], {Role::kHead});
  }
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const std::vector<int> leg = pathUp(s, side == Side::kLeft ? leftLeg : rightLeg, hips);
    const int foot = footIndex(rest, s, leg);
    if (foot >= 2) {
      give(leg[foot], {Role::kFoot, side});
      give(leg[foot - 1], {Role::kCalf, side});
      give(leg[foot - 2], {Role::kThigh, side});
      if (foot + 1 < static_cast<int>(leg.size())) give(leg[foot + 1], {Role::kToe, side});
    }
    const std::vector<int>& arm = side == Side::kLeft ? leftArm : rightArm;
    int hand = static_cast<int>(arm.size()) - 1;
    for (std::size_t k = 0; k < arm.size(); ++k) {
      if (s.children(arm[k]).size() >= 2) {
        hand = static_cast<int>(k);
        break;
      }
    }
    if (hand >= 2) {
      give(arm[hand], {Role::kHand, side});
      give(arm[hand - 1], {Role::kForearm, side});
      give(arm[hand - 2], {Role::kUpperArm, side});
      if (hand >= 3) give(arm[hand - 3], {Role::kClavicle, side});
    }
  }
}

void inferByShape(const Skeleton& s, RoleMap& m) {
  const int n = s.jointCount();
  if (n < 10) return;
  const Pose rest(s);
  const auto at = [&](int j) { return rest.world[j].translation; };
  std::vector<int> leaves;
  float lo = at(0).y, hi = at(0).y;
  for (int j = 0; j < n; ++j) {
    if (s.children(j).empty()) leaves.push_back(j);
    lo = std::min(lo, at(j).y);
    hi = std::max(hi, at(j).y);
  }
  const float size = hi - lo;
  if (!(size > 0) || leaves.size() < 5) return;
  // Feet: the lowest leaf, then the lowest on another leg: whose chain meets the first's high
  // above the floor (at the hips), not at a foot (a second toe), whichever way the rig faces.
  std::vector<int> byHeight = leaves;
  std::stable_sort(byHeight.begin(), byHeight.end(), [&](int a, int b) { return at(a).y < at(b).y; });
  const int foot1 = byHeight[0];
  int foot2 = -1;
  const auto flat = [](glm::vec3 v) { return glm::vec3(v.x, 0.0f, v.z); };
  for (std::size_t k = 1; k < byHeight.size() && foot2 < 0; ++k) {
    const int c = byHeight[k];
    const int meet = commonAncestor(s, foot1, c);
    if (at(c).y < lo + 0.25f * size && meet >= 0 && at(meet).y >= lo + 0.3f * size && glm::length(flat(at(c) - at(foot1))) > 1e-3f * size) foot2 = c;
  }
  if (foot2 < 0) return;
  const int hips = commonAncestor(s, foot1, foot2);
  if (hips < 0 || at(hips).y < lo + 0.3f * size) return;
  // Facing from the feet: ankle to toe tip, over both legs.
  glm::vec3 ahead(0.0f);
  for (const int leaf : {foot1, foot2}) {
    const std::vector<int> leg = pathUp(s, leaf, hips);
    const int foot = footIndex(rest, s, leg);
    if (foot >= 0 && foot + 1 < static_cast<int>(leg.size())) ahead += flat(at(leaf) - at(leg[foot]));
  }
  const glm::vec3 forward = glm::length(ahead) > 1e-4f * size ? glm::normalize(ahead) : glm::vec3(0, 0, 1);
  const glm::vec3 leftward(forward.z, 0.0f, -forward.x);  // up x forward
  const auto outLeft = [&](int j) { return glm::dot(at(j) - at(hips), leftward); };
  const int leftLeg = outLeft(foot1) > outLeft(foot2) ? foot1 : foot2, rightLeg = leftLeg == foot1 ? foot2 : foot1;
  // Hands: above the hips, outside the legs' chains, farthest out on each side.
  std::vector<bool> inLeg(n, false);
  for (int leaf : {foot1, foot2}) {
    for (int j : pathUp(s, leaf, hips)) inLeg[j] = true;
  }
  int leftHand = -1, rightHand = -1;
  for (int c : leaves) {
    if (inLeg[c] || at(c).y < at(hips).y) continue;
    bool under = false;
    for (int p = c; p >= 0 && !under; p = s.parent(p)) under = p == hips;
    if (!under && hips != 0) continue;
    const float dx = outLeft(c);
    if (dx > 0 && (leftHand < 0 || dx > outLeft(leftHand))) leftHand = c;
    if (dx < 0 && (rightHand < 0 || dx < outLeft(rightHand))) rightHand = c;
  }
  if (leftHand < 0 || rightHand < 0) return;
  const int chest = commonAncestor(s, leftHand, rightHand);
  const std::vector<int> spine = pathUp(s, chest, hips);
  if (chest < 0 || chest == hips || spine.empty()) return;
  // Head: the highest leaf under the chest outside the arms.
  const std::vector<int> leftArm = pathUp(s, leftHand, chest), rightArm = pathUp(s, rightHand, chest);
  std::vector<bool> inArm(n, false);
  for (const auto* arm : {&leftArm, &rightArm}) {
    for (int j : *arm) inArm[j] = true;
  }
  int top = -1;
  for (int c : leaves) {
    if (inArm[c] || inLeg[c] || pathUp(s, c, chest).empty()) continue;
    if (top < 0 || at(c).y > at(top).y) top = c;
  }
  const std::vector<int> neckAndHead = top >= 0 ? pathUp(s, top, chest) : std::vector<int>{};
  giveShapeRoles(s, rest, {hips, spine, neckAndHead, leftLeg, rightLeg, leftArm, rightArm}, m);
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
  bool csFamily = false, rigify = false;
  for (int j = 0; j < s.jointCount(); ++j) {
    csFamily = csFamily || normalise(s.name(j)).first == "collar";
    rigify = rigify || lower(s.name(j)).rfind("def-spine", 0) == 0;
  }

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
    found[j] = roleOf(n, side, csFamily, rigify);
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
  m.by_shape.assign(s.jointCount(), false);
  inferByStructure(s, m);
  // Names that gave no limb at all: the shape gives the body.
  bool limbByName = false;
  for (int j = 0; j < s.jointCount(); ++j) limbByName = limbByName || (m.role_of_joint[j] && m.role_of_joint[j]->side != Side::kCenter);
  if (!limbByName && overrides.empty()) {  // a mapping file is the user's word: never replaced
    RoleMap shaped;
    shaped.role_of_joint.assign(s.jointCount(), std::nullopt);
    shaped.by_structure.assign(s.jointCount(), false);
    shaped.by_shape.assign(s.jointCount(), false);
    inferByShape(s, shaped);
    if (shaped.joint(Role::kHips) >= 0 && shaped.joint(Role::kHand, Side::kLeft) >= 0 && shaped.joint(Role::kFoot, Side::kRight) >= 0) m = shaped;
  }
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
  throw std::invalid_argument("skeleton is missing roles a body motion needs: " + missing + " (joints seen: " + seen + ")");
}

}  // namespace kine
