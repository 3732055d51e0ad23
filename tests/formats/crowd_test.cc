// The crowd's size estimates (formats/crowd.h), on which kine crowd refuses a crowd too large
// to write, against the bytes the glTF and MAXScript writers really produce: an upper bound,
// and not far above (a refusal must not turn away a crowd that would have fitted). The files
// grow by a small constant per member (what members share is written once), and a MAXScript
// whose members share key tables still keys each member with its own variant from its own
// offset, as kine export keys that variant alone.
#include "formats/crowd.h"

#include <algorithm>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "formats/crowd_gltf.h"
#include "formats/crowd_maxscript.h"
#include "formats/maxscript.h"
#include "kine/biped.h"
#include "kine/fk.h"
#include "kine/obb.h"
#include "kine/scene.h"
#include "learn/door_scene.h"

namespace kine::formats {
namespace {

// Every joint turning at every frame (the writers key only joints that move).
MotionClip everyJointMoving(const Skeleton& s, int frames, std::uint64_t seed) {
  RawClip c = makeRestClip(s, frames, 1.0f / 30.0f);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) {
      c.rotation(f, j) = glm::normalize(glm::quat(glm::vec3(angle(rng), angle(rng), angle(rng))));
    }
    c.translation(f, 0) = glm::vec3(0.01f * f, 0.9f, 0.02f * f);
  }
  return buildClip(s, std::move(c));
}

TEST(CrowdSize, EstimatesBoundTheWrittenFilesFromAbove) {
  const auto biped = [](float height) {
    BipedOptions o;
    o.height = height;
    return o;
  };
  const Skeleton short_ = makeBiped(biped(1.5f)), tall = makeBiped(biped(1.9f));
  const MotionClip a = everyJointMoving(short_, 120, 1), b = everyJointMoving(tall, 75, 2);
  std::vector<CrowdMember> crowd(3);
  const Skeleton* skeletons[] = {&short_, &tall, &short_};
  const MotionClip* clips[] = {&a, &b, &a};
  for (int k = 0; k < 3; ++k) {
    crowd[k].skeleton = skeletons[k];
    crowd[k].clip = clips[k];
    crowd[k].biped = biped(k == 1 ? 1.9f : 1.5f);
    crowd[k].label = "member " + std::to_string(k);
    crowd[k].root_name = "Bip00" + std::to_string(k + 1);
    crowd[k].place = glm::vec3(1.5f * k, 0, 0);
    crowd[k].offset_frames = 20 * k;
  }
  const double ms = static_cast<double>(writeCrowdMaxScript(crowd).size());
  const double msEstimate = static_cast<double>(estimateCrowdMaxScriptBytes(crowd));
  EXPECT_GE(msEstimate, ms);
  EXPECT_LE(msEstimate, 1.6 * ms) << "MAXScript: estimated " << msEstimate << ", written " << ms;

  GltfWriteOptions o;
  o.binary = true;
  const double glb = static_cast<double>(crowdGltfBytes(crowd, "crowd.glb", o).main.size());
  const double glbEstimate = static_cast<double>(estimateCrowdGltfBytes(crowd));
  EXPECT_GE(glbEstimate, glb);
  EXPECT_LE(glbEstimate, 1.6 * glb) << "GLB: estimated " << glbEstimate << ", written " << glb;

  // The MAXScript streamed is the same text as the one built whole.
  std::ostringstream streamed;
  writeCrowdMaxScript(streamed, crowd);
  EXPECT_EQ(streamed.str(), writeCrowdMaxScript(crowd));
}

BipedOptions bipedOf(float height) {
  BipedOptions o;
  o.height = height;
  return o;
}

// Two characters x two variants each, shared by `n` members at places and offsets of their own.
struct Library {
  Skeleton short_ = makeBiped(bipedOf(1.5f)), tall = makeBiped(bipedOf(1.9f));
  MotionClip clips[4] = {everyJointMoving(short_, 120, 1), everyJointMoving(short_, 90, 2), everyJointMoving(tall, 75, 3),
                         everyJointMoving(tall, 110, 4)};
  std::vector<CrowdMember> crowd(int n) const {
    std::vector<CrowdMember> out(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const int v = k % 4;
      out[k].skeleton = v < 2 ? &short_ : &tall;
      out[k].clip = &clips[v];
      out[k].biped = bipedOf(v < 2 ? 1.5f : 1.9f);
      out[k].label = "member " + std::to_string(k) + " v" + std::to_string(v);
      char root[16];
      std::snprintf(root, sizeof root, "Bip%03d", k + 1);
      out[k].root_name = root;
      out[k].place = glm::vec3(1.5f * static_cast<float>(k % 7), 0.0f, -1.5f * static_cast<float>(k / 7));
      out[k].offset_frames = (k * 7) % 31;
    }
    return out;
  }
};

std::size_t glbSize(const std::vector<CrowdMember>& crowd) {
  GltfWriteOptions o;
  o.binary = true;
  return crowdGltfBytes(crowd, "crowd.glb", o).main.size();
}

TEST(CrowdSize, BytesPerMemberStayConstantFromNToTwoN) {
  const Library library;
  const int n = 24;
  const std::vector<CrowdMember> a = library.crowd(n), b = library.crowd(2 * n), c = library.crowd(4 * n);
  // The first n members write the tables; after them each member adds the same few bytes.
  const double glbStep1 = static_cast<double>(glbSize(b) - glbSize(a)) / n, glbStep2 = static_cast<double>(glbSize(c) - glbSize(b)) / (2 * n);
  const double msStep1 = static_cast<double>(writeCrowdMaxScript(b).size() - writeCrowdMaxScript(a).size()) / n;
  const double msStep2 = static_cast<double>(writeCrowdMaxScript(c).size() - writeCrowdMaxScript(b).size()) / (2 * n);
  EXPECT_NEAR(glbStep2, glbStep1, 0.05 * glbStep1) << "GLB bytes per member from N to 2N and from 2N to 4N";
  EXPECT_NEAR(msStep2, msStep1, 0.05 * msStep1) << "MAXScript bytes per member from N to 2N and from 2N to 4N";
  // And the few bytes are far below what keying a member at every crowd frame took (a
  // float32 quaternion per joint and frame in the GLB, a matrix line in the MAXScript): the
  // keys are written per variant.
  const double keysPerMember = static_cast<double>(crowdFrameCount(a)) * library.short_.jointCount();
  EXPECT_LT(glbStep1, 0.2 * 16 * keysPerMember) << glbStep1;
  EXPECT_LT(msStep1, 0.02 * static_cast<double>(kMaxScriptKeyBytes) * keysPerMember) << msStep1;
  // The estimates grow alike and stay above.
  for (const auto* crowd : {&a, &b, &c}) {
    EXPECT_GE(estimateCrowdGltfBytes(*crowd), glbSize(*crowd));
    EXPECT_LE(static_cast<double>(estimateCrowdGltfBytes(*crowd)), 1.6 * static_cast<double>(glbSize(*crowd)));
    EXPECT_GE(estimateCrowdMaxScriptBytes(*crowd), writeCrowdMaxScript(*crowd).size());
    EXPECT_LE(static_cast<double>(estimateCrowdMaxScriptBytes(*crowd)), 1.6 * static_cast<double>(writeCrowdMaxScript(*crowd).size()));
  }
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The "(matrix3 ...)" texts of a line, in order.
std::vector<std::string> matrices(const std::string& line) {
  std::vector<std::string> out;
  for (std::size_t at = line.find("(matrix3 "); at != std::string::npos; at = line.find("(matrix3 ", at + 1)) {
    int depth = 0;
    std::size_t end = at;
    for (; end < line.size(); ++end) {
      depth += line[end] == '(' ? 1 : line[end] == ')' ? -1 : 0;
      if (depth == 0) break;
    }
    out.push_back(line.substr(at, end + 1 - at));
  }
  return out;
}

// "[a,b,c]" with parenthesised negatives, the first of the line after `from`.
glm::dvec3 firstPoint(const std::string& line, std::size_t from = 0) {
  const std::size_t open = line.find('[', from), close = line.find(']', open);
  std::string inner = line.substr(open + 1, close - open - 1);
  for (char& ch : inner) if (ch == '(' || ch == ')' || ch == ',') ch = ' ';
  std::istringstream in(inner);
  glm::dvec3 p;
  in >> p.x >> p.y >> p.z;
  return p;
}

TEST(CrowdMaxScript, MembersShareTheirVariantsTableAndEachPlaysItFromItsOwnOffsetAndPlace) {
  const Library library;
  const std::vector<CrowdMember> crowd = library.crowd(10);
  const std::string text = writeCrowdMaxScript(crowd);
  const std::vector<std::string> ls = linesOf(text);

  // One table per variant, defined once, before any member plays it; the function once.
  std::map<std::string, std::vector<std::string>> tables;  // name -> rows
  std::string current;
  for (const std::string& l : ls) {
    if (l.rfind("kineKeys", 0) == 0 && l.find(" = #(") != std::string::npos) {
      current = l.substr(0, l.find(' '));
      EXPECT_EQ(tables.count(current), 0u) << current << " defined twice";
      tables[current];
    } else if (!current.empty() && l.rfind("\t#(", 0) == 0) {
      tables[current].push_back(l);
    } else if (l == ")") {
      current.clear();
    }
  }
  ASSERT_EQ(tables.size(), 4u);
  std::size_t functions = 0;
  for (std::size_t at = text.find("fn kinePlay "); at != std::string::npos; at = text.find("fn kinePlay ", at + 1)) ++functions;
  EXPECT_EQ(functions, 1u);

  // Each member: its Biped, then one kinePlay line naming its variant's table, its offset and
  // its place (Max centimetres: x, -z, y).
  std::map<const MotionClip*, std::string> tableOfClip;
  std::size_t member = 0;
  for (std::size_t i = 0; i < ls.size(); ++i) {
    if (ls[i].rfind("kinePlay ", 0) != 0) continue;
    ASSERT_LT(member, crowd.size());
    const CrowdMember& c = crowd[member];
    const std::regex play(R"(kinePlay kineNodes (kineKeys\d+) (\d+) (\[.*\]))");
    std::smatch m;
    ASSERT_TRUE(std::regex_match(ls[i], m, play)) << ls[i];
    const std::string table = m[1];
    EXPECT_EQ(std::stoi(m[2]), c.offset_frames) << ls[i];
    const glm::dvec3 place = firstPoint(m[3]);
    EXPECT_NEAR(place.x, 100.0 * c.place.x, 1e-3);
    EXPECT_NEAR(place.y, -100.0 * c.place.z, 1e-3);
    EXPECT_NEAR(place.z, 100.0 * c.place.y, 1e-3);
    // Its own Biped just before, renamed.
    bool created = false, renamed = false;
    for (std::size_t b = i; b-- > 0 && ls[b].rfind("kinePlay ", 0) != 0 && ls[b].rfind("kineKeys", 0) != 0;) {
      created = created || ls[b].rfind("bip = biped.createNew ", 0) == 0;
      renamed = renamed || ls[b] == "bip.controller.rootName = \"" + c.root_name + "\"";
    }
    EXPECT_TRUE(created && renamed) << c.root_name;
    // One table per clip: members of one variant share it, members of others do not.
    const auto [it, first] = tableOfClip.emplace(c.clip, table);
    EXPECT_EQ(it->second, table) << c.label;
    if (first) {
      for (const auto& [clip, name] : tableOfClip) EXPECT_TRUE(clip == c.clip || name != table) << c.label;
    }
    ++member;
  }
  EXPECT_EQ(member, crowd.size());

  // Each table's rows are the keys kine export writes for that variant alone: row f holds
  // frame f's root position and the rotations, node for node, of its "at time f" block.
  for (const auto& [clip, name] : tableOfClip) {
    const Skeleton& s = clip == &library.clips[0] || clip == &library.clips[1] ? library.short_ : library.tall;
    MaxScriptOptions o;
    o.mode = MaxScriptMode::kBiped;
    o.biped = bipedOf(&s == &library.short_ ? 1.5f : 1.9f);
    const std::vector<std::string> single = linesOf(writeMaxScript(s, *clip, nullptr, o));
    const std::vector<std::string>& rows = tables.at(name);
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(clip->frameCount())) << name;
    int frame = -1;
    std::vector<std::string> keyed;
    glm::dvec3 pos(0.0);
    const auto compare = [&] {
      if (frame < 0) return;
      const std::string& row = rows[static_cast<std::size_t>(frame)];
      EXPECT_EQ(matrices(row), keyed) << name << " row " << frame + 1;
      const glm::dvec3 rowPos = firstPoint(row);
      EXPECT_LT(glm::length(rowPos - pos), 1e-3) << name << " row " << frame + 1;
    };
    for (const std::string& l : single) {
      if (l.find("\tat time ") == 0) {
        compare();
        frame = std::stoi(l.substr(9));
        keyed.clear();
      }
      if (l.find(" #pos ") != std::string::npos) pos = firstPoint(l, l.find(" #pos "));
      if (l.find(" #rotation ") != std::string::npos) keyed.push_back(matrices(l).at(0));
    }
    compare();
    EXPECT_EQ(frame + 1, clip->frameCount());
  }

  // Valid text: negatives parenthesised, brackets balanced (outside comments and strings).
  int round = 0, square = 0;
  for (const std::string& l : ls) {
    if (l.rfind("--", 0) == 0) continue;
    bool inString = false;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const char ch = l[i];
      if (ch == '"') inString = !inString;
      if (inString) continue;
      if (ch == '-') {
        ASSERT_TRUE(i > 0 && l[i - 1] == '(') << "unparenthesised minus: " << l;
      }
      round += ch == '(' ? 1 : ch == ')' ? -1 : 0;
      square += ch == '[' ? 1 : ch == ']' ? -1 : 0;
      ASSERT_GE(round, 0) << l;
      ASSERT_GE(square, 0) << l;
    }
  }
  EXPECT_EQ(round, 0);
  EXPECT_EQ(square, 0);
}

// A walk through the door: the root from the start to 2 m ahead, the door from closed to its
// widest, every joint turning.
MotionClip walkThrough(const Skeleton& s, const Scene& scene, int frames, std::uint64_t seed) {
  RawClip c = makeRestClip(s, frames, 1.0f / 30.0f, static_cast<int>(scene.hinges.size()));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> angle(-0.3f, 0.3f);
  const glm::vec3 start = c.translation(0, 0);
  for (int f = 0; f < frames; ++f) {
    const float u = static_cast<float>(f) / static_cast<float>(frames - 1);
    for (int j = 1; j < s.jointCount(); ++j) c.rotation(f, j) = glm::normalize(glm::quat(glm::vec3(angle(rng), angle(rng), angle(rng))));
    c.translation(f, 0) = start + glm::vec3(0.0f, 0.0f, 2.0f * u);
    for (std::size_t h = 0; h < scene.hinges.size(); ++h) c.hinge(f, static_cast<int>(h)) = u * scene.hinges[h].max_radians;
  }
  return buildClip(s, std::move(c));
}

Obb moved(const Obb& box, const Transform& by) {
  return {by.apply(box.center), glm::mat3_cast(by.rotation) * box.axes, box.half_extents};
}

// Every box of a member (its scene's objects and its body's boxes) at frame f, placed.
std::vector<Obb> boxesAt(const CrowdMember& m, int f) {
  std::vector<Obb> out;
  std::vector<float> angles;
  for (int h = 0; h < m.clip->hingeCount(); ++h) angles.push_back(m.clip->hinge(f, h));
  Transform place;
  place.translation = m.place;
  for (int o = 0; m.scene && o < static_cast<int>(m.scene->objects.size()); ++o) out.push_back(moved(worldBox(*m.scene, o, angles), place));
  Pose pose(*m.skeleton);
  poseAtFrame(*m.skeleton, *m.clip, f, pose);
  for (int j = 0; j < m.skeleton->jointCount(); ++j) {
    if (m.skeleton->box(j)) out.push_back(moved(*m.skeleton->box(j), place * pose.world[j]));
  }
  return out;
}

// Whether any box of one member at any of its frames overlaps (kine's SAT) any box of another
// at any of its frames: whatever their time offsets, no two members meet.
bool anyTwoMeet(const std::vector<CrowdMember>& crowd, std::string& which) {
  std::vector<std::vector<std::vector<Obb>>> boxes(crowd.size());  // member, sampled frame, box
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    for (int f = 0; f < crowd[k].clip->frameCount(); f += 6) boxes[k].push_back(boxesAt(crowd[k], f));
    boxes[k].push_back(boxesAt(crowd[k], crowd[k].clip->frameCount() - 1));
  }
  for (std::size_t a = 0; a < crowd.size(); ++a) {
    for (std::size_t b = a + 1; b < crowd.size(); ++b) {
      for (const auto& at : boxes[a]) {
        for (const auto& bt : boxes[b]) {
          for (const Obb& p : at) {
            for (const Obb& q : bt) {
              if (overlaps(p, q) || overlaps(q, p)) {
                which = crowd[a].label + " and " + crowd[b].label;
                return true;
              }
            }
          }
        }
      }
    }
  }
  return false;
}

TEST(CrowdLayout, NoTwoMembersScenesOrBodiesOverlapInKinesObbs) {
  // Three door scenes of different sizes (the default; a wider wall, a door pulled open toward
  // the character; a narrow wall further away), each walked through by a body of its own.
  learn::DoorSceneOptions wide, narrow;
  wide.wall_width = 6.0f;
  wide.swing_toward = true;
  wide.door_width = 1.1f;
  narrow.wall_width = 1.6f;
  narrow.wall_distance = 0.8f;
  const Scene scenes[3] = {learn::makeDoorScene({}), learn::makeDoorScene(wide), learn::makeDoorScene(narrow)};
  const Skeleton bodies[3] = {makeBiped(bipedOf(1.75f)), makeBiped(bipedOf(1.5f)), makeBiped(bipedOf(1.95f))};
  const MotionClip clips[3] = {walkThrough(bodies[0], scenes[0], 60, 1), walkThrough(bodies[1], scenes[1], 45, 2), walkThrough(bodies[2], scenes[2], 70, 3)};
  for (const char* layout : {"grid", "line"}) {
    for (const int n : {2, 5, 7}) {
      std::vector<CrowdMember> crowd(static_cast<std::size_t>(n));
      std::vector<CrowdFootprint> footprints;
      for (int k = 0; k < n; ++k) {
        crowd[k].skeleton = &bodies[k % 3];
        crowd[k].clip = &clips[k % 3];
        crowd[k].scene = &scenes[k % 3];
        crowd[k].label = "member " + std::to_string(k + 1);
        footprints.push_back(crowdFootprint(crowd[k]));
      }
      const CrowdLayout placed = crowdLayout(footprints, layout, 1.5f);
      ASSERT_EQ(placed.places.size(), crowd.size());
      for (int k = 0; k < n; ++k) crowd[k].place = placed.places[k];
      std::string which;
      EXPECT_FALSE(anyTwoMeet(crowd, which)) << layout << " of " << n << ": " << which << " overlap";
      EXPECT_GE(placed.column_spacing, 6.0f) << "the widest wall";

      // The check can fail: the same members 1.5 m apart (kine crowd's old grid) meet.
      const CrowdLayout tight = crowdLayout(std::vector<CrowdFootprint>(footprints.size()), layout, 1.5f);
      for (int k = 0; k < n; ++k) crowd[k].place = tight.places[k];
      EXPECT_TRUE(anyTwoMeet(crowd, which)) << layout << " of " << n << " at 1.5 m";
    }
  }
}

}  // namespace
}  // namespace kine::formats
