#include "formats/maxscript.h"

#include "formats/detail/maxscript_character.h"
#include "kine/rig/biped_names.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

namespace kine::formats {

namespace {

// Ours -> Max: (x, y, z) -> (x, -z, y).
glm::dvec3 toMax(const glm::dvec3& v) { return {v.x, -v.z, v.y}; }
glm::dmat3 toMax(const glm::dmat3& r) {
  const glm::dmat3 C(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0));  // columns: images of x, y, z
  return C * r * glm::transpose(C);
}

// A number as MAXScript must read it: negatives in parentheses.
void number(std::string& out, double v, int digits = 6) {
  if (std::fabs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
  if (v < 0) {
    out += '(';
    out.append(buf, r.ptr);
    out += ')';
  } else {
    out.append(buf, r.ptr);
  }
}

void point3(std::string& out, const glm::dvec3& p, int digits = 6) {
  out += '[';
  number(out, p.x, digits);
  out += ',';
  number(out, p.y, digits);
  out += ',';
  number(out, p.z, digits);
  out += ']';
}

// (matrix3 [row1] [row2] [row3] [pos]): Max matrices are row-vector: row i is local axis i.
void matrix3(std::string& out, const glm::dmat3& axes, const glm::dvec3& pos) {
  out += "(matrix3 ";
  point3(out, axes[0]);
  out += ' ';
  point3(out, axes[1]);
  out += ' ';
  point3(out, axes[2]);
  out += ' ';
  point3(out, pos, 4);
  out += ')';
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The biped.getNode call for a Biped joint (the name after the root), or "".
std::string bipedNode(const std::string& part) {
  const BipedPart* p = findBipedPart(part);
  if (!p || p->max_limb.empty()) return "";
  const std::string call = "biped.getNode bip " + std::string(p->max_limb);
  return p->max_link > 0 ? call + " link:" + std::to_string(p->max_link) : call;
}

}  // namespace

glm::dmat3 maxRestBoneFrame(const Skeleton& s, int joint) {
  const Pose rest(s);
  const std::vector<int> kids = s.children(joint);
  glm::dvec3 x(0, 0, 1);  // up, for joints without a child (and the trunk)
  if (!kids.empty()) {
    const glm::dvec3 d = toMax(glm::dvec3(rest.world[kids.front()].translation - rest.world[joint].translation));
    if (glm::length(d) > 1e-9) x = glm::normalize(d);
  }
  const glm::dvec3 forward(0, -1, 0);  // the character faces +Z in our frame, -Y in Max's
  glm::dvec3 z = forward - glm::dot(forward, x) * x;
  if (glm::length(z) < 1e-6) z = glm::dvec3(0, 0, 1) - x.z * x;
  z = glm::normalize(z);
  const glm::dvec3 y = glm::cross(z, x);
  return glm::dmat3(x, y, z);
}

namespace detail {

MaxCharacter appendMaxCharacter(std::string& out, const Skeleton& s, const MaxScriptOptions& o, const MaxPlacement& placement) {
  const double cm = 100.0;
  // The animated nodes, root first, and how to reach each of them.
  MaxCharacter c;
  std::vector<int>& joints = c.joints;
  std::vector<std::string> lookups;
  const std::string root = s.name(0);
  const std::string& nodesVar = placement.nodes_variable;
  auto nameOf = [&](int j) {
    if (placement.root_name.empty()) return s.name(j);
    const std::string& n = s.name(j);
    return n.rfind(root, 0) == 0 ? placement.root_name + n.substr(root.size()) : placement.root_name + " " + n;
  };
  if (o.mode == MaxScriptMode::kBiped) {
    validate(o.biped);
    if (root != o.biped.root_name) throw std::invalid_argument("MAXScript Biped mode: expected the root '" + o.biped.root_name + "', found '" + root + "'");
    const BipedOptions& b = o.biped;
    out += "bip = biped.createNew ";
    number(out, b.height * cm, 3);
    out += " (-90.0) ";
    if (placement.place == glm::dvec3(0.0)) out += "[0.0,0.0,0.0]";
    else point3(out, toMax(placement.place) * cm, 4);
    out += " arms:true neckLinks:" + std::to_string(b.neck_links) + " spineLinks:" + std::to_string(b.spine_links) +
           " legLinks:3 tailLinks:0 ponytail1Links:0 ponytail2Links:0 fingers:" + std::to_string(b.fingers) +
           " fingerLinks:" + std::to_string(b.finger_links) + " toes:" + std::to_string(std::max(1, b.toes)) +
           " toeLinks:" + std::to_string(b.toe_links) + " ankleAttach:0.2 trianglePelvis:false triangleNeck:true\n";
    out += "bip.controller.rootName = " + quoted(nameOf(0)) + "\n";
    if (!placement.quiet) {
      out += "-- angle (-90) faces the biped along -Y, Max's view of kine's +Z; clavicles on the top spine link, thighs on the pelvis.\n";
    }
    joints.push_back(0);
    lookups.push_back("bip");
    for (int j = 1; j < s.jointCount(); ++j) {
      const std::string& n = s.name(j);
      if (n.rfind(root + " ", 0) != 0) continue;
      const std::string node = bipedNode(n.substr(root.size() + 1));
      if (node.empty()) continue;
      joints.push_back(j);
      lookups.push_back(node);
    }
    if (joints.size() < 10) throw std::invalid_argument("MAXScript Biped mode: expected a Biped skeleton, found too few Biped joints");
  } else {
    for (int j = 0; j < s.jointCount(); ++j) {
      joints.push_back(j);
      lookups.push_back("getNodeByName " + quoted(nameOf(j)) + " exact:true");
      out += "p = Point name:" + quoted(nameOf(j)) + " size:4 box:true cross:false\n";
      if (s.parent(j) >= 0) out += "p.parent = getNodeByName " + quoted(nameOf(s.parent(j))) + " exact:true\n";
    }
  }
  out += nodesVar + " = #(";
  for (std::size_t k = 0; k < lookups.size(); ++k) out += (k ? ", " : "") + std::string("(") + lookups[k] + ")";
  out += ")\n";
  c.rest.resize(joints.size());
  for (std::size_t k = 0; k < joints.size(); ++k) {
    c.rest[k] = o.mode == MaxScriptMode::kBiped ? maxRestBoneFrame(s, joints[k]) : glm::dmat3(1.0);
  }
  c.biped = o.mode == MaxScriptMode::kBiped;
  return c;
}

void appendMaxKeys(std::string& out, const Skeleton& s, const MotionClip& clip, const MaxCharacter& c, const MaxPlacement& placement,
                   const std::function<void(std::string&, int)>& more) {
  const double cm = 100.0;
  Pose pose(s);
  const int keys = placement.frames.empty() ? clip.frameCount() : static_cast<int>(placement.frames.size());
  out += "with animate on\n(\n";
  for (int g = 0; g < keys; ++g) {
    const int f = placement.frames.empty() ? g : placement.frames[g];
    poseAtFrame(s, clip, f, pose);
    out += "\tat time " + std::to_string(g) + "\n\t(\n";
    for (std::size_t k = 0; k < c.joints.size(); ++k) {
      const int j = c.joints[k];
      const glm::dmat3 world = toMax(glm::dmat3(glm::mat3_cast(pose.world[j].rotation))) * c.rest[k];
      glm::dvec3 at(pose.world[j].translation);
      if (placement.place != glm::dvec3(0.0)) at += placement.place;
      const glm::dvec3 pos = toMax(at) * cm;
      const std::string node = placement.nodes_variable + "[" + std::to_string(k + 1) + "]";
      if (c.biped) {
        if (k == 0) {
          out += "\t\tbiped.setTransform " + node + " #pos ";
          point3(out, pos, 4);
          out += " true\n";
        }
        out += "\t\tbiped.setTransform " + node + " #rotation (";
        matrix3(out, world, glm::dvec3(0.0));
        out += " as quat) true\n";
      } else {
        out += "\t\t" + node + ".transform = ";
        matrix3(out, world, pos);
        out += "\n";
      }
    }
    if (more) more(out, f);
    out += "\t)\n";
  }
  out += ")\n";
}

MaxSceneNodes appendMaxScene(std::string& out, const Scene& scene, const glm::dvec3& place, const std::string& prefix) {
  const double cm = 100.0;
  MaxSceneNodes nodes;
  std::vector<std::string>& hinges = nodes.hinges;
  std::vector<std::string>& movers = nodes.movers;
  for (std::size_t h = 0; h < scene.hinges.size(); ++h) {
    const std::string var = "kineHinge" + std::to_string(h + 1);
    hinges.push_back(var);
    out += var + " = Dummy name:" + quoted(prefix + scene.hinges[h].name) + " boxsize:[5,5,5] pos:";
    point3(out, toMax(glm::dvec3(scene.hinges[h].pivot) + place) * cm, 4);
    out += "\n";
  }
  for (std::size_t mv = 0; mv < scene.movers.size(); ++mv) {
    const std::string var = "kineMover" + std::to_string(mv + 1);
    movers.push_back(var);
    out += var + " = Dummy name:" + quoted(prefix + scene.movers[mv].name) + " boxsize:[5,5,5] pos:";
    if (place == glm::dvec3(0.0)) out += "[0,0,0]";
    else point3(out, toMax(place) * cm, 4);
    out += "\n";
  }
  for (const SceneObject& obj : scene.objects) {
    // Box: width along its X, length along Y, height along Z, pivot at the bottom centre.
    const glm::dvec3 h = glm::dvec3(obj.box.half_extents) * cm;
    const glm::dvec3 centre = toMax(glm::dvec3(obj.box.center) + place) * cm;
    out += "b = Box name:" + quoted(prefix + obj.name) + " width:";
    number(out, 2 * h.x, 4);
    out += " length:";
    number(out, 2 * h.z, 4);
    out += " height:";
    number(out, 2 * h.y, 4);
    out += "\nb.transform = ";
    // The box's local X is its width axis, Z (up) its height axis: our box axes a0 and a1 in
    // Max's world, and Y = Z x X = -a2.
    const glm::dmat3 a(obj.box.axes);
    const glm::dmat3 boxAxes(toMax(a[0]), -toMax(a[2]), toMax(a[1]));
    matrix3(out, boxAxes, centre - boxAxes[2] * h.y);
    out += "\n";
    if (obj.hinge >= 0) out += "b.parent = " + hinges[obj.hinge] + "\n";
    if (obj.mover >= 0) out += "b.parent = " + movers[obj.mover] + "\n";
  }
  return nodes;
}

void appendMaxPlayFunction(std::string& out) {
  out += "-- kinePlay keys a variant's table on a Biped's nodes: row 1 (the root's position, each node's rotation\n"
         "-- as nodes lists them, then each hinge's rotation and each mover's offset) at frame t0, row 2 at t0 + 1,\n"
         "-- ..., the member's place added to the root's position; its door's hinges turn about their pivots.\n"
         "-- Before its first key a Biped holds the first pose, after its last the last.\n"
         "fn kinePlay nodes keys t0 place hinges:#() pivots:#() movers:#() =\n(\n"
         "\tlocal t = t0\n"
         "\tlocal n = nodes.count + 1\n"
         "\twith animate on\n\t(\n"
         "\t\tfor row in keys do\n\t\t(\n"
         "\t\t\tat time t\n\t\t\t(\n"
         "\t\t\t\tbiped.setTransform nodes[1] #pos (row[1] + place) true\n"
         "\t\t\t\tfor j = 1 to nodes.count do biped.setTransform nodes[j] #rotation row[j + 1] true\n"
         "\t\t\t\tfor h = 1 to hinges.count do hinges[h].transform = row[n + h] * (transMatrix pivots[h])\n"
         "\t\t\t\tfor v = 1 to movers.count do movers[v].pos = row[n + hinges.count + v] + place\n"
         "\t\t\t)\n\t\t\tt += 1\n\t\t)\n\t)\n\tok\n)\n";
}

void appendMaxKeyTable(std::string& out, const std::string& name, const Skeleton& s, const MotionClip& clip, const MaxCharacter& c, const Scene* scene) {
  const double cm = 100.0;
  Pose pose(s);
  out += name + " = #(\n";
  for (int f = 0; f < clip.frameCount(); ++f) {
    poseAtFrame(s, clip, f, pose);
    out += "\t#(";
    point3(out, toMax(glm::dvec3(pose.world[0].translation)) * cm, 4);
    for (std::size_t k = 0; k < c.joints.size(); ++k) {
      const glm::dmat3 world = toMax(glm::dmat3(glm::mat3_cast(pose.world[c.joints[k]].rotation))) * c.rest[k];
      out += ", (";
      matrix3(out, world, glm::dvec3(0.0));
      out += " as quat)";
    }
    if (scene) {
      for (std::size_t h = 0; h < scene->hinges.size() && static_cast<int>(h) < clip.hingeCount(); ++h) {
        out += ", ";
        matrix3(out, toMax(glm::dmat3(glm::mat3_cast(glm::angleAxis(clip.hinge(f, static_cast<int>(h)), scene->hinges[h].axis)))), glm::dvec3(0.0));
      }
      for (std::size_t mv = 0; mv < scene->movers.size() && static_cast<int>(mv) < clip.moverCount(); ++mv) {
        out += ", ";
        point3(out, toMax(glm::dvec3(clip.mover(f, static_cast<int>(mv)))) * cm, 4);
      }
    }
    out += f + 1 < clip.frameCount() ? "),\n" : ")\n";
  }
  out += ")\n";
}

void appendMaxPoint(std::string& out, const glm::dvec3& ours) { point3(out, toMax(ours) * 100.0, 4); }

void appendMaxHeader(std::string& out, const std::string& title, float frame_time, int frames) {
  out += "-- " + title + ", written by kine. Run it in 3ds Max with MAXScript > Run Script.\n";
  out += "-- Max's world is Z-up in centimetres: Max (x, y, z) = kine (x, -z, y) * 100.\n";
  out += "units.SystemType = #centimeters\n";
  out += "frameRate = " + std::to_string(static_cast<int>(std::lround(1.0 / frame_time))) + "\n";
  out += "animationRange = interval 0 " + std::to_string(frames - 1) + "\n";
}

}  // namespace detail

std::string writeMaxScript(const Skeleton& s, const MotionClip& clip, const Scene* scene, const MaxScriptOptions& o) {
  if (clip.jointCount() != s.jointCount() || clip.frameCount() < 1) {
    throw std::invalid_argument("MAXScript: expected a motion of the skeleton's " + std::to_string(s.jointCount()) + " joints");
  }
  const double cm = 100.0;
  std::string out;
  detail::appendMaxHeader(out, o.title, clip.frameTime(), clip.frameCount());
  const detail::MaxPlacement placement;
  const detail::MaxCharacter character = detail::appendMaxCharacter(out, s, o, placement);

  // Scene objects as boxes; hinged ones under a dummy at the hinge.
  std::vector<std::string> hinges, movers;
  if (scene) {
    const detail::MaxSceneNodes nodes = detail::appendMaxScene(out, *scene, glm::dvec3(0.0), "");
    hinges = nodes.hinges;
    movers = nodes.movers;
  }

  // Keys at every frame, with the hinges' and movers' keys in each frame's block.
  detail::appendMaxKeys(out, s, clip, character, placement, [&](std::string& text, int f) {
    if (!scene) return;
    for (std::size_t h = 0; h < hinges.size() && static_cast<int>(h) < clip.hingeCount(); ++h) {
      const SceneHinge& hinge = scene->hinges[h];
      const glm::dmat3 r = toMax(glm::dmat3(glm::mat3_cast(glm::angleAxis(clip.hinge(f, static_cast<int>(h)), hinge.axis))));
      text += "\t\t" + hinges[h] + ".transform = ";
      matrix3(text, r, toMax(glm::dvec3(hinge.pivot)) * cm);
      text += "\n";
    }
    for (std::size_t mv = 0; mv < movers.size() && static_cast<int>(mv) < clip.moverCount(); ++mv) {
      text += "\t\t" + movers[mv] + ".pos = ";
      point3(text, toMax(glm::dvec3(clip.mover(f, static_cast<int>(mv)))) * cm, 4);
      text += "\n";
    }
  });
  return out;
}

}  // namespace kine::formats
