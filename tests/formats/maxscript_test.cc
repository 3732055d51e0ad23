// MAXScript read as text: every key present, negatives parenthesised, brackets balanced, and
// the emitted values parsed back reproduce the clip's world transforms.
#include "formats/maxscript.h"

#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "learn/bake.h"
#include "learn/door_task.h"

namespace kine::formats {
namespace {

struct Written {
  learn::DoorTask task{makeBiped(), learn::DoorTaskOptions{}};
  learn::TrainingResult result = learn::train(task, learn::TrainingOptions{});
  MotionClip clip = learn::bakeSolution(task, result.solution);
  std::string text(MaxScriptMode mode) const {
    MaxScriptOptions o;
    o.mode = mode;
    return writeMaxScript(task.skeleton(), clip, &task.world().scene(), o);
  }
};

glm::dvec3 toMax(glm::vec3 v) { return glm::dvec3(v.x, -v.z, v.y) * 100.0; }

// "[a,b,c]" with parenthesised negatives -> numbers.
std::vector<glm::dvec3> points(const std::string& line) {
  std::vector<glm::dvec3> out;
  const std::regex point(R"(\[([^\]]*)\])");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), point); it != std::sregex_iterator(); ++it) {
    std::string inner = (*it)[1];
    if (inner.find(',') == std::string::npos) continue;  // an array index such as kineNodes[3]
    for (char& c : inner) if (c == '(' || c == ')') c = ' ';
    std::replace(inner.begin(), inner.end(), ',', ' ');
    std::istringstream in(inner);
    glm::dvec3 p;
    in >> p.x >> p.y >> p.z;
    out.push_back(p);
  }
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(MaxScript, NegativesAreParenthesisedAndBracketsBalance) {
  const Written w;
  for (const MaxScriptMode mode : {MaxScriptMode::kBiped, MaxScriptMode::kNodes}) {
    int round = 0, square = 0;
    for (const std::string& l : lines(w.text(mode))) {
      if (l.rfind("--", 0) == 0) continue;  // comments
      bool inString = false;
      for (std::size_t i = 0; i < l.size(); ++i) {
        const char c = l[i];
        if (c == '"') inString = !inString;
        if (inString) continue;
        if (c == '-') {
          ASSERT_TRUE(i > 0 && l[i - 1] == '(') << "unparenthesised minus: " << l;
        }
        round += c == '(' ? 1 : c == ')' ? -1 : 0;
        square += c == '[' ? 1 : c == ']' ? -1 : 0;
        ASSERT_GE(round, 0) << l;
        ASSERT_GE(square, 0) << l;
      }
      ASSERT_EQ(square, 0) << l;
    }
    EXPECT_EQ(round, 0);
  }
}

TEST(MaxScript, BipedIsCreatedWithEveryStructureParameterAndKeyedEveryFrameRootFirst) {
  const Written w;
  const std::string text = w.text(MaxScriptMode::kBiped);
  EXPECT_NE(text.find("units.SystemType = #centimeters"), std::string::npos);
  EXPECT_NE(text.find("frameRate = 30"), std::string::npos);
  EXPECT_NE(text.find("animationRange = interval 0 " + std::to_string(w.clip.frameCount() - 1)), std::string::npos);
  for (const char* p : {"biped.createNew 175.000 (-90.0) [0.0,0.0,0.0]", "arms:true", "neckLinks:1", "spineLinks:2", "legLinks:3",
                        "tailLinks:0", "ponytail1Links:0", "ponytail2Links:0", "fingers:1", "fingerLinks:1", "toes:1",
                        "toeLinks:1", "ankleAttach:", "trianglePelvis:false", "triangleNeck:true"}) {
    EXPECT_NE(text.find(p), std::string::npos) << p;
  }
  EXPECT_NE(text.find("(biped.getNode bip #rarm link:2)"), std::string::npos);
  EXPECT_NE(text.find("with animate on"), std::string::npos);
  // Each frame: the root's position first, then one rotation per node.
  const std::vector<std::string> ls = lines(text);
  int frames = 0, rotations = 0, positions = 0;
  bool firstInFrame = false;
  for (const std::string& l : ls) {
    if (l.find("at time ") != std::string::npos) {
      ++frames;
      firstInFrame = true;
    }
    if (l.find("#pos") != std::string::npos) {
      EXPECT_TRUE(firstInFrame) << l;
      EXPECT_NE(l.find("kineNodes[1] #pos"), std::string::npos) << l;
      ++positions;
    }
    if (l.find("#rotation") != std::string::npos) {
      EXPECT_NE(l.find(" as quat) true"), std::string::npos) << l;
      ++rotations;
      firstInFrame = false;
    }
  }
  EXPECT_EQ(frames, w.clip.frameCount());
  EXPECT_EQ(positions, w.clip.frameCount());
  EXPECT_EQ(rotations, w.clip.frameCount() * 20);  // COM, pelvis, 2 spine, neck, head, 2 x 4 arm, 2 x 3 leg
}

TEST(MaxScript, KeyedValuesReproduceTheClipsWorldTransforms) {
  const Written w;
  const Skeleton& s = w.task.skeleton();
  const std::vector<glm::vec3> world = worldPositions(s, w.clip);
  const int n = s.jointCount();
  // Node order as in kineNodes: the root, then Biped joints in skeleton order.
  const std::vector<std::string> names = {"Bip01", "Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine1", "Bip01 Neck", "Bip01 Head",
                                          "Bip01 L Clavicle", "Bip01 L UpperArm", "Bip01 L Forearm", "Bip01 L Hand",
                                          "Bip01 R Clavicle", "Bip01 R UpperArm", "Bip01 R Forearm", "Bip01 R Hand",
                                          "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot", "Bip01 R Thigh", "Bip01 R Calf", "Bip01 R Foot"};
  int frame = -1, checked = 0;
  for (const std::string& l : lines(w.text(MaxScriptMode::kBiped))) {
    if (l.find("at time ") != std::string::npos) frame = std::stoi(l.substr(l.find("at time ") + 8));
    if (l.find("#pos") != std::string::npos) {
      const glm::dvec3 p = points(l).at(0);
      EXPECT_LT(glm::distance(p, toMax(world[frame * n])), 1e-3) << "frame " << frame;
    }
    const std::size_t at = l.find("kineNodes[");
    if (at == std::string::npos || l.find("#rotation") == std::string::npos) continue;
    const int k = std::stoi(l.substr(at + 10)) - 1;
    const int j = s.find(names.at(k));
    const std::vector<glm::dvec3> rows = points(l);
    ASSERT_EQ(rows.size(), 4u) << l;
    // Rows are orthonormal and the first is the bone's direction in Max's world.
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(glm::dot(rows[a], rows[b]), a == b ? 1.0 : 0.0, 1e-5) << l;
    const std::vector<int> kids = s.children(j);
    const glm::dvec3 bone = toMax(world[frame * n + kids.front()]) - toMax(world[frame * n + j]);
    if (glm::length(bone) > 1e-3) {
      EXPECT_NEAR(glm::dot(rows[0], glm::normalize(bone)), 1.0, 1e-5) << names[k] << " frame " << frame;
      ++checked;
    }
  }
  EXPECT_GT(checked, w.clip.frameCount() * 15);
}

TEST(MaxScript, PlainNodesCarryTheWorldTransformOfEveryJoint) {
  const Written w;
  const Skeleton& s = w.task.skeleton();
  const std::vector<glm::vec3> world = worldPositions(s, w.clip);
  const std::string text = w.text(MaxScriptMode::kNodes);
  EXPECT_NE(text.find("p = Point name:\"Bip01 L UpperArm\""), std::string::npos);
  EXPECT_NE(text.find("p.parent = getNodeByName \"Bip01 L Clavicle\" exact:true"), std::string::npos);
  int frame = -1, checked = 0;
  for (const std::string& l : lines(text)) {
    if (l.find("at time ") != std::string::npos) frame = std::stoi(l.substr(l.find("at time ") + 8));
    const std::size_t at = l.find("kineNodes[");
    if (at == std::string::npos || l.find(".transform") == std::string::npos) continue;
    const int j = std::stoi(l.substr(at + 10)) - 1;
    const std::vector<glm::dvec3> rows = points(l);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_LT(glm::distance(rows[3], toMax(world[frame * s.jointCount() + j])), 1e-3);
    ++checked;
  }
  EXPECT_EQ(checked, w.clip.frameCount() * s.jointCount());
}

TEST(MaxScript, TheDoorIsABoxOnAKeyedHinge) {
  const Written w;
  const std::string text = w.text(MaxScriptMode::kBiped);
  EXPECT_NE(text.find("Box name:\"door\" width:90.0000 length:4.0000 height:200.0000"), std::string::npos);
  EXPECT_NE(text.find("kineHinge1 = Dummy name:\"door hinge\""), std::string::npos);
  // The last key turns the hinge by the open angle about Max's Z.
  const std::vector<std::string> ls = lines(text);
  std::string last;
  for (const std::string& l : ls) if (l.find("kineHinge1.transform") != std::string::npos) last = l;
  const std::vector<glm::dvec3> rows = points(last);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_NEAR(std::acos(rows[0].x), w.task.doorOpenRadians(), 1e-5);
  EXPECT_NEAR(rows[2].z, 1.0, 1e-9);
}

}  // namespace
}  // namespace kine::formats
