// BVH: write-read round trips in every rotation order, gimbal lock, the cs profile, the
// structure real readers need, and one test per malformed-file case.
#include "formats/bvh.h"

#include <random>
#include <sstream>

#include <charconv>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/rotation.h"

namespace kine::formats {
namespace {

MotionClip randomClip(const Skeleton& s, int frames, std::uint64_t seed) {
  RawClip c = makeRestClip(s, frames, 1.0f / 30.0f);
  std::mt19937_64 rng(seed);
  std::vector<float> angles(s.dofCount());
  Pose pose(s);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) {
      for (std::size_t k = 0; k < s.dofs(j).size(); ++k) {
        const Dof& d = s.dofs(j)[k];
        angles[s.firstDof(j) + k] = std::uniform_real_distribution<float>(d.min_radians, d.max_radians)(rng);
      }
    }
    applyDofAngles(s, angles, pose);
    for (int j = 0; j < s.jointCount(); ++j) c.rotation(f, j) = pose.local_rotations[j];
    c.translation(f, 0) = glm::vec3(std::uniform_real_distribution<float>(-2, 2)(rng), 0.9f, std::uniform_real_distribution<float>(-2, 2)(rng));
  }
  return buildClip(s, std::move(c));
}

std::string withUnderscores(std::string n) {
  for (char& ch : n) if (ch == ' ') ch = '_';
  return n;
}

// parseBvh's InputError message, or "no error" for a file it reads.
std::string parseError(std::string_view text, const std::string& name) {
  try {
    (void)parseBvh(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

BvhAnimation readBack(const std::string& text, double metresPerUnit) {
  const BvhFile r = parseBvh(text, "test.bvh");
  BvhReadOptions o;
  o.metres_per_unit = metresPerUnit;
  return toAnimation(r, o);
}

TEST(Bvh, RoundTripInEveryRotationOrderAndUnit) {
  const Skeleton s = makeBiped();
  const MotionClip clip = randomClip(s, 12, 5);
  const std::vector<glm::vec3> ours = worldPositions(s, clip);
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    for (const BvhUnits units : {BvhUnits::kCentimetres, BvhUnits::kMetres}) {
      BvhWriteOptions o;
      o.rotation_order = order;
      o.units = units;
      const BvhAnimation back = readBack(writeBvh(s, clip, o), units == BvhUnits::kCentimetres ? 0.01 : 1.0);
      ASSERT_EQ(back.clip.frameCount(), clip.frameCount());
      const std::vector<glm::vec3> theirs = worldPositions(back.skeleton, back.clip);
      for (int j = 0; j < s.jointCount(); ++j) {
        // End sites come back named after their parent.
        const std::string name = s.children(j).empty() ? withUnderscores(s.name(s.parent(j))) + "_End" : withUnderscores(s.name(j));
        const int k = back.skeleton.find(name);
        ASSERT_GE(k, 0) << s.name(j);
        for (int f = 0; f < clip.frameCount(); ++f) {
          const glm::vec3 a = ours[f * s.jointCount() + j], b = theirs[f * back.skeleton.jointCount() + k];
          ASSERT_LT(glm::distance(a, b), 1e-5f) << order << " " << s.name(j) << " frame " << f;
          if (!s.children(j).empty()) {
            const float dot = std::fabs(glm::dot(clip.rotation(f, j), back.clip.rotation(f, k)));
            ASSERT_GT(dot, 1.0f - 1e-6f) << order << " " << s.name(j) << " frame " << f;
          }
        }
      }
    }
  }
}

TEST(Bvh, StableAtGimbalLock) {
  // One joint, rotations whose middle angle is exactly +-90 degrees in each order.
  RawSkeleton raw;
  raw.joints.push_back({"root", -1, {0, 0, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"a", 0, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"b", 1, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  const Skeleton s = buildSkeleton(raw);
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    auto axis = [](char c) { return c == 'X' ? glm::dvec3(1, 0, 0) : c == 'Y' ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1); };
    RawClip raw = makeRestClip(s, 4, 0.04f);
    const double middles[] = {90.0, -90.0, 89.9999, -90.0001};
    for (int f = 0; f < 4; ++f) {
      const glm::dmat3 m = composeRotation(glm::radians(glm::dvec3(37.0, middles[f], -61.0)), axis(order[0]), axis(order[1]), axis(order[2]));
      raw.rotation(f, 1) = glm::quat(glm::quat_cast(glm::mat3(m)));
    }
    const MotionClip clip = buildClip(s, raw);
    BvhWriteOptions o;
    o.rotation_order = order;
    const BvhAnimation back = readBack(writeBvh(s, clip, o), 0.01);
    for (int f = 0; f < 4; ++f) {
      const glm::mat3 a = glm::mat3_cast(clip.rotation(f, 1)), b = glm::mat3_cast(back.clip.rotation(f, 1));
      for (int c = 0; c < 3; ++c) EXPECT_LT(glm::distance(a[c], b[c]), 1e-6f) << order << " frame " << f;
    }
  }
}

TEST(Bvh, WrittenFilesHaveTheShapeRealReadersNeed) {
  const Skeleton s = makeBiped();
  const std::string text = writeBvh(s, randomClip(s, 7, 1));
  std::istringstream in(text);
  std::string line, previous;
  int motionLines = -1, frames = -1;
  bool motion = false;
  while (std::getline(in, line)) {
    const std::string trimmed = line.substr(line.find_first_not_of('\t') == std::string::npos ? 0 : line.find_first_not_of('\t'));
    if (motion) {
      if (trimmed.rfind("Frames:", 0) == 0) frames = std::stoi(trimmed.substr(7));
      else if (trimmed.rfind("Frame Time:", 0) == 0) motionLines = 0;
      else if (motionLines >= 0 && !trimmed.empty()) ++motionLines;
      continue;
    }
    if (trimmed == "MOTION") motion = true;
    if (trimmed.find('{') != std::string::npos || trimmed.find('}') != std::string::npos) {
      EXPECT_TRUE(trimmed == "{" || trimmed == "}") << "brace not alone: " << line;
    }
    if (trimmed.rfind("CHANNELS", 0) == 0) {
      EXPECT_EQ(previous.rfind("OFFSET", 0), 0u) << line;
    }
    if (trimmed.rfind("JOINT ", 0) == 0 || trimmed.rfind("ROOT ", 0) == 0) {
      EXPECT_EQ(trimmed.find(' ', trimmed.find(' ') + 1), std::string::npos) << "space in a name: " << line;
    }
    previous = trimmed;
  }
  EXPECT_EQ(frames, 7);
  EXPECT_EQ(motionLines, 7);
  EXPECT_NE(text.find("ROOT Bip01\n{\n\tOFFSET 0.000000 0.000000 0.000000\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
            std::string::npos) << text.substr(0, 300);
  EXPECT_NE(text.find("JOINT Bip01_L_UpperArm"), std::string::npos);
  EXPECT_NE(text.find("End Site"), std::string::npos);
}

TEST(Bvh, CharacterStudioNamesKeepTheMotionOfTheJointsTheyName) {
  const Skeleton s = makeBiped();
  const MotionClip clip = randomClip(s, 5, 9);
  BvhWriteOptions o;
  o.names = BvhNames::kCharacterStudio;
  const std::string text = writeBvh(s, clip, o);
  EXPECT_EQ(text.find("Bip01"), std::string::npos);
  EXPECT_NE(text.find("ROOT Hips"), std::string::npos);
  EXPECT_EQ(text.find("Finger"), std::string::npos);
  const BvhAnimation back = readBack(text, 0.01);
  const std::vector<glm::vec3> ours = worldPositions(s, clip), theirs = worldPositions(back.skeleton, back.clip);
  const std::pair<const char*, const char*> pairs[] = {{"Bip01 Pelvis", "Hips"},      {"Bip01 L Thigh", "LeftHip"},
                                                       {"Bip01 R Calf", "RightKnee"}, {"Bip01 L Foot", "LeftAnkle"},
                                                       {"Bip01 Spine1", "Chest2"},    {"Bip01 L Clavicle", "LeftCollar"},
                                                       {"Bip01 R UpperArm", "RightShoulder"}, {"Bip01 L Forearm", "LeftElbow"},
                                                       {"Bip01 R Hand", "RightWrist"}, {"Bip01 Head", "Head"},
                                                       {"Bip01 HeadNub", "Head_End"}, {"Bip01 R Toe0", "RightToe"}};
  for (const auto& [ourName, csName] : pairs) {
    const int j = s.find(ourName), k = back.skeleton.find(csName);
    ASSERT_GE(k, 0) << csName;
    for (int f = 0; f < clip.frameCount(); ++f) {
      EXPECT_LT(glm::distance(ours[f * s.jointCount() + j], theirs[f * back.skeleton.jointCount() + k]), 1e-5f) << csName;
    }
  }
}

TEST(Bvh, ReaderToleratesWhatRealFilesContain) {
  const std::string text =
      "HIERARCHY\r\nROOT mixamorig:Hips\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\r\n"
      "\tJOINT Left Up Leg {\r\n\t\tOFFSET .5 -1E1 +0\r\n\t\tCHANNELS 3 Xrotation Zrotation Yrotation\r\n"
      "\t\tJOINT Bare\r\n\t\t{\r\n\t\t\tOFFSET 0 -10 0\r\n\t\t\tEnd Site Toe\r\n\t\t\t{\r\n\t\t\t\tOFFSET 0 0 5\r\n\t\t\t}\r\n\t\t}\r\n\t}\r\n}\r\n"
      "MOTION\r\nFrames:\t2\r\nFrame Time: .0083333\r\n1 2 3 0 90 0 0 0 1E-16\r\n-1 2 3 0 0 45 .5 0 0\r\n";
  const BvhFile r = parseBvh(text, "real.bvh");
  ASSERT_EQ(r.joints.size(), 4u);
  EXPECT_EQ(r.joints[0].name, "mixamorig:Hips");
  EXPECT_EQ(r.joints[1].name, "Left Up Leg");
  EXPECT_EQ(r.joints[2].channels.size(), 0u);
  EXPECT_EQ(r.joints[3].name, "Toe");
  EXPECT_TRUE(r.joints[3].end_site);
  EXPECT_DOUBLE_EQ(r.joints[1].offset.x, 0.5);
  EXPECT_DOUBLE_EQ(r.joints[1].offset.y, -10.0);
  EXPECT_EQ(r.frames, 2);
  EXPECT_NEAR(r.frame_time, 0.0083333, 1e-12);
  const BvhAnimation a = toAnimation(r, {0.01, false});
  EXPECT_NEAR(a.clip.translation(1, 0).x, -0.01f, 1e-7f);
  // Y then X then Z: frame 0 turns 90 degrees about X.
  const glm::vec3 down = a.clip.rotation(0, 0) * glm::vec3(0, 1, 0);
  EXPECT_NEAR(down.z, 1.0f, 1e-6f);
  // Positions can also add to the OFFSET, the three.js way.
  BvhReadOptions add;
  add.metres_per_unit = 0.01;
  add.positions_add_to_offset = true;
  EXPECT_NEAR(toAnimation(r, add).clip.translation(0, 0).x, 0.01f, 1e-7f);
}

struct Malformed {
  const char* name;
  std::string text;
  const char* expected;  // a part of the error: "file:line:column: expected ..."
};

TEST(Bvh, MalformedFilesAreRejectedWithLineAndColumn) {
  const std::string head = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zrotation\n}\nMOTION\n";
  const Malformed cases[] = {
      {"truncated frame", head + "Frames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n", "bad.bvh:11:4: expected 3 values on this motion line, found 2 (a truncated frame)"},
      {"non-finite value", head + "Frames: 1\nFrame Time: 0.1\n1 nan 3\n", "bad.bvh:10:3: expected a finite number, found 'nan'"},
      {"frame time zero", head + "Frames: 1\nFrame Time: 0\n1 2 3\n", "bad.bvh:9:13: expected a Frame Time > 0, found '0'"},
      {"negative frame time", head + "Frames: 1\nFrame Time: -0.1\n1 2 3\n", "bad.bvh:9:13: expected a Frame Time > 0"},
      {"missing brace", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xposition\nMOTION\nFrames: 0\nFrame Time: 0.1\n",
       "bad.bvh:6:1: expected JOINT, End Site or '}', found 'MOTION'"},
      {"extra brace", head.substr(0, head.size() - 7) + "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n", "bad.bvh:7:1: expected MOTION, found an unbalanced '}'"},
      {"more frames than said", head + "Frames: 1\nFrame Time: 0.1\n1 2 3\n4 5 6\n", "bad.bvh:11:1: expected 1 motion lines (Frames:), found more"},
      {"fewer frames than said", head + "Frames: 3\nFrame Time: 0.1\n1 2 3\n", "expected 3 motion lines (Frames:), found 1"},
      {"unknown channel", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 2 Xposition Wrotation\n}\n", "bad.bvh:5:24: expected a channel"},
      {"too many channels", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 7\n}\n", "bad.bvh:5:12: expected 0 to 6 channels, found 7"},
      {"not a number", head + "Frames: 1\nFrame Time: 0.1\n1 two 3\n", "bad.bvh:10:3: expected a number, found 'two'"},
      {"empty", "", "bad.bvh:1:1: expected 'HIERARCHY', found the end of the file"},
      {"a frame count no file this size holds", head + "Frames: 100000000\nFrame Time: 0.1\n1 2 3\n", "expected 100000000 motion lines (Frames:), found 1"},
      {"a sub-normal frame time", head + "Frames: 1\nFrame Time: 1e-320\n1 2 3\n", "bad.bvh:9:13: expected a Frame Time from 1e-6 to 3600 seconds, found '1e-320'"},
      {"a value past any motion", head + "Frames: 1\nFrame Time: 0.1\n1 1e308 3\n", "bad.bvh:10:3: expected a number of at most 1e30, found '1e308'"},
      {"an offset past any body", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 1e31 0\n}\n", "bad.bvh:4:12: expected a number of at most 1e30"},
      {"a repeated channel", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Xrotation Xrotation\n}\n",
       "bad.bvh:5:24: expected each channel once in Hips, found a repeated Xrotation"},
  };
  for (const Malformed& c : cases) {
    const std::string error = parseError(c.text, "bad.bvh");
    EXPECT_NE(error, "no error") << c.name;
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << c.name << ": one line";
  }
}

// Motion values take a fast decimal path; it must give std::from_chars's double exactly, for
// short and long mantissas, signs, leading dots and zeros, and exponents (which take the slow path).
TEST(Bvh, MotionValuesEqualFromChars) {
  std::mt19937_64 rng(31);
  std::vector<std::string> words = {"0", "-0", ".5", "-.0083333", "1E-16", "12345678901234567", "0.1234567890123456", "+3.25", "100."};
  for (int k = 0; k < 3000; ++k) {
    char buf[64];
    const double v = std::uniform_real_distribution<double>(-1000, 1000)(rng);
    std::snprintf(buf, sizeof buf, "%.*f", static_cast<int>(rng() % 14), v);
    words.push_back(buf);
  }
  std::string text = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xposition\n}\nMOTION\nFrames: " + std::to_string(words.size()) +
                     "\nFrame Time: 0.1\n";
  for (const std::string& w : words) text += w + "\n";
  const BvhFile r = parseBvh(text, "values.bvh");
  for (std::size_t k = 0; k < words.size(); ++k) {
    const char* b = words[k].data() + (words[k][0] == '+');
    double expected = 0;
    std::from_chars(b, words[k].data() + words[k].size(), expected);
    ASSERT_EQ(r.values[k], expected) << words[k] << " (seed 31)";
    ASSERT_EQ(std::signbit(r.values[k]), std::signbit(expected)) << words[k];
  }
}

// Long motions are parsed on two threads, each half in place: the values and an error's
// line and column must be those of the one-thread pass.
TEST(Bvh, LongFilesParseTheSameOnTwoThreads) {
  std::string text = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zrotation\n}\nMOTION\n";
  const int frames = 300000;  // about 6 MB, past the two-thread threshold
  text += "Frames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
  for (int f = 0; f < frames; ++f) text += std::to_string(f) + " " + std::to_string(f % 7) + ".5 -" + std::to_string(f % 13) + "\n";
  const BvhFile r = parseBvh(text, "long.bvh");
  ASSERT_EQ(r.values.size(), static_cast<std::size_t>(frames) * 3);
  for (int f = 0; f < frames; f += 997) {
    ASSERT_EQ(r.values[static_cast<std::size_t>(f) * 3], f);
    ASSERT_EQ(r.values[static_cast<std::size_t>(f) * 3 + 1], f % 7 + 0.5);
    ASSERT_EQ(r.values[static_cast<std::size_t>(f) * 3 + 2], -(f % 13));
  }
  // A bad value in the second half and another in the first: the first is reported.
  std::string bad = text;
  const std::size_t late = bad.rfind("\n", bad.size() - 100);
  bad.insert(late + 1, "x");
  const std::string second = parseError(bad, "long.bvh");
  EXPECT_NE(second.find("long.bvh:300003:1: expected a number, found 'x299993'"), std::string::npos) << second;  // frame f on line 10 + f
  const std::size_t early = bad.find("\n100 ");
  bad.insert(early + 1, "y");
  const std::string first = parseError(bad, "long.bvh");
  EXPECT_NE(first.find("long.bvh:110:1: expected a number, found 'y100'"), std::string::npos) << first;
}

// Names from a glTF may hold anything: braces, newlines, tabs, nothing, or become equal once
// sanitised. Every file kine writes reads back, one distinct joint per joint, in order.
Skeleton hostileNamedChain() {
  const char* names[] = {"hips", "a{b", "a}b", "arm\nleft", "arm left", "arm_left", "", "joint", "c\td\r", "a_b_2", "tail"};
  RawSkeleton raw;
  for (int k = 0; k < static_cast<int>(std::size(names)); ++k) {
    RawJoint j;
    j.name = names[k];
    if (j.name.empty()) j.name = std::string(1, '\0');  // the builder wants a name; a NUL is as bad as none
    j.parent = k - 1;
    j.offset = k == 0 ? glm::vec3(0.0f) : glm::vec3(0.0f, 0.1f, 0.0f);
    j.dofs = {RawDof{"x", {1, 0, 0}, -90, 90}};
    raw.joints.push_back(j);
  }
  return buildSkeleton(raw);
}

TEST(Bvh, HostileJointNamesAreWrittenSoTheFileReadsBack) {
  const Skeleton s = hostileNamedChain();
  const std::string text = writeBvh(s, randomClip(s, 3, 7));
  const BvhFile r = parseBvh(text, "hostile.bvh");
  std::vector<std::string> names;
  for (const BvhJoint& j : r.joints) {
    if (!j.end_site) names.push_back(j.name);
  }
  ASSERT_EQ(static_cast<int>(names.size()), s.jointCount() - 1);  // the last joint is an End Site
  const std::vector<std::string> expected = {"hips", "a_b", "a_b_3", "arm_left", "arm_left_2", "arm_left_3", "_", "joint", "c_d_", "a_b_2"};
  EXPECT_EQ(names, expected);
  for (const std::string& n : names) EXPECT_EQ(n.find_first_of(" \t\r\n{}"), std::string::npos) << n;
}

TEST(Bvh, BadOptionsAreRejected) {
  const Skeleton s = makeBiped();
  BvhWriteOptions o;
  o.rotation_order = "XXY";
  EXPECT_THROW(writeBvh(s, buildClip(s, makeRestClip(s, 1, 0.1f)), o), std::invalid_argument);
  EXPECT_THROW(parseBvhNames("max"), std::invalid_argument);
  EXPECT_THROW(parseBvhUnits("mm"), std::invalid_argument);
}

}  // namespace
}  // namespace kine::formats
