// kine batch merge and kine crowd as a user runs them: a small batch (8 Bipeds x the door
// under fk x 3 variants) learned, merged into a library whose index matches the jobs, and
// placed as a crowd whose glTF Assimp reads as 8 skeletons at their places, each moving as
// the single-character export of its variant (also read by Assimp) moved by its place and
// started at its offset; the Khronos validator finds no error; bad input is exit 2 naming
// the file or option, with nothing written.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <utility>

#include <sys/wait.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/base64_text.h"
#include "tests/formats/assimp_world.h"
#include "tests/tools/cli_run.h"
#include "tools/batch_hash.h"

namespace {

namespace fs = std::filesystem;
using kine_test::runKine;
using kine_test::slurpFile;

std::string work(const std::string& name) {
  const std::string d = testing::TempDir() + "kine_crowd_cli_" + std::to_string(::getpid()) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json readJson(const std::string& path) { return nlohmann::json::parse(slurpFile(path)); }

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// `text` with its "@" removed, and the "line:column" where the "@" stood (counted here,
// independently of kine's reader).
std::pair<std::string, std::string> markedText(const std::string& text) {
  const std::size_t at = text.find('@');
  int line = 1, column = 1;
  for (std::size_t k = 0; k < at; ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {text.substr(0, at) + text.substr(at + 1), std::to_string(line) + ":" + std::to_string(column)};
}

// 8 Bipeds of different heights x the door under fk x `variants` variants, learned and merged
// into DIR/library. Returns DIR.
std::string learnedLibrary(const std::string& name, int variants = 3) {
  const std::string dir = work(name);
  std::string characters;
  const char* heights[] = {"1.30", "1.36", "1.42", "1.48", "1.54", "1.60", "1.66", "1.72"};
  for (int k = 0; k < 8; ++k) {
    characters += std::string(k ? ", " : "") + "{\"name\": \"c" + std::to_string(k + 1) + "\", \"biped\": {\"height\": " + heights[k] + "}}";
  }
  writeText(dir + "/manifest.json", "{\"characters\": [" + characters + "], \"actions\": [{\"task\": \"door\", \"control\": \"fk\"}], \"variants\": " +
                                        std::to_string(variants) + ", \"seed\": 7}\n");
  const auto plan = runKine("batch plan " + dir + "/manifest.json -o " + dir + "/batch");
  EXPECT_EQ(plan.status, 0) << plan.err;
  const auto run = runKine("batch run " + dir + "/batch");
  EXPECT_EQ(run.status, 0) << run.err;
  const auto merge = runKine("batch merge " + dir + "/batch -o " + dir + "/library");
  EXPECT_EQ(merge.status, 0) << merge.err;
  return dir;
}

bool validatorAccepts(const std::string& file, std::string& report) {
  const std::string command = std::string(KINE_NODE) + " " + KINE_VALIDATOR + "/validate.mjs " + file + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return false;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) report.append(buf, n);
  return pclose(pipe) == 0 && report.find(" 0 errors") != std::string::npos;
}

// "  Bip003: c3 door-fk v1 at (1.50, 1.50), from 0.53 s" lines of kine crowd's summary.
struct Placed {
  std::string root, label;
  double seconds = 0;
  glm::dvec3 place{0.0};
};
std::vector<Placed> placedLines(const std::string& out) {
  std::vector<Placed> placed;
  const std::regex line(R"(\n  (\S+): (.+) at \((\S+), (\S+)\), from (\S+) s)");
  for (std::sregex_iterator it(out.begin(), out.end(), line), end; it != end; ++it) {
    placed.push_back({(*it)[1], (*it)[2], std::stod((*it)[5]), glm::dvec3(std::stod((*it)[3]), 0.0, std::stod((*it)[4]))});
  }
  return placed;
}

TEST(BatchMerge, TheIndexMatchesTheJobsAndCopiesTheirActions) {
  const std::string dir = learnedLibrary("merge", 2);
  const nlohmann::json plan = readJson(dir + "/batch/jobs.json");
  const nlohmann::json index = readJson(dir + "/library/library.json");
  EXPECT_EQ(index["format"], "kine-crowd-library");
  EXPECT_EQ(index["version"], 1);
  ASSERT_EQ(index["entries"].size(), plan["jobs"].size());
  EXPECT_TRUE(index["left_out"].empty());
  for (std::size_t k = 0; k < plan["jobs"].size(); ++k) {
    const nlohmann::json& job = plan["jobs"][k];
    const nlohmann::json& e = index["entries"][k];
    const std::string out = dir + "/batch/" + job["out"].get<std::string>();
    const nlohmann::json done = readJson(out + "/done.json");
    EXPECT_EQ(e["character"], job["character"]);
    EXPECT_EQ(e["action"], job["action"]);
    EXPECT_EQ(e["variant"], job["variant"]);
    EXPECT_EQ(e["job"], job["index"]);
    EXPECT_EQ(e["seed"], job["seed"]);
    EXPECT_EQ(e["solution_length"], done["solution_length"]);
    EXPECT_EQ(e["inputs_hash"], done["inputs_hash"]);
    const std::string copy = slurpFile(dir + "/library/" + e["file"].get<std::string>());
    EXPECT_EQ(copy, slurpFile(out + "/action.json")) << e["file"];
    EXPECT_EQ(e["sha256"], kine::cli::sha256Hex(copy));
  }

  // A job not done is left out, said, and the exit status is 1; the rest are merged.
  const std::string leftOut = dir + "/batch/" + plan["jobs"][3]["out"].get<std::string>() + "/done.json";
  fs::remove(leftOut);
  const auto r = runKine("batch merge " + dir + "/batch -o " + dir + "/partial");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("left out job 3 " + plan["jobs"][3]["character"].get<std::string>() + "/door-fk/v2: pending"), std::string::npos) << r.err;
  const nlohmann::json partial = readJson(dir + "/partial/library.json");
  EXPECT_EQ(partial["entries"].size(), plan["jobs"].size() - 1);
  ASSERT_EQ(partial["left_out"].size(), 1u);
  EXPECT_EQ(partial["left_out"][0]["job"], 3);

  // No job done: exit 2, nothing written.
  for (const auto& job : plan["jobs"]) fs::remove(dir + "/batch/" + job["out"].get<std::string>() + "/done.json");
  const auto none = runKine("batch merge " + dir + "/batch -o " + dir + "/none");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("jobs.json: expected at least one finished job"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir + "/none"));
}

TEST(Crowd, EightCharactersOfThreeVariantsInAssimpAtTheirPlacesMovingAsTheirVariants) {
  const std::string dir = learnedLibrary("crowd");
  const auto r = runKine("crowd " + dir + "/library -n 8 -o " + dir + "/crowd.glb -o " + dir + "/crowd.ms --seed 3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("repeat"), std::string::npos) << r.err;  // 24 variants for 8 places: none repeats
  const std::vector<Placed> placed = placedLines(r.out);
  ASSERT_EQ(placed.size(), 8u) << r.out;
  std::set<std::string> labels, bodies;
  for (const Placed& p : placed) {
    labels.insert(p.label);
    bodies.insert(p.label.substr(0, p.label.find(' ')));
  }
  EXPECT_EQ(labels.size(), 8u) << "each plays a different variant";
  EXPECT_EQ(bodies.size(), 8u) << "and is a different body";

  const double frameTime = 1.0 / 30;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(dir + "/crowd.glb", 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  unsigned skinned = 0;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) skinned += scene->mMeshes[k]->mNumBones > 10u;
  EXPECT_EQ(skinned, 8u) << "a skinned body each (and the doors' box meshes)";
  ASSERT_EQ(scene->mNumAnimations, 1u);
  const double ticks = scene->mAnimations[0]->mTicksPerSecond > 0 ? scene->mAnimations[0]->mTicksPerSecond : 1.0;
  const int frames = static_cast<int>(std::lround(scene->mAnimations[0]->mDuration / ticks / frameTime)) + 1;
  const auto crowd = kine::test::assimpWorld(scene, frames, frameTime);

  // The places: 3 columns along X, rows along -Z, centred on the origin, far enough apart for
  // the doors (tests/formats/crowd_test.cc checks they never overlap).
  for (int k = 0; k < 8; ++k) {
    const Placed& p = placed[k];
    const glm::dvec3 place = p.place;
    EXPECT_NEAR(place.x, (k % 3 - 1) * (placed[2].place.x - placed[1].place.x), 0.011) << p.root;
    EXPECT_NEAR(place.z, -(k / 3 - 1) * (placed[0].place.z - placed[3].place.z), 0.011) << p.root;
    EXPECT_GE(placed[2].place.x - placed[1].place.x, 4.0) << "the doors' walls are 4 m wide";
    const aiNode* root = scene->mRootNode->FindNode(p.root.c_str());
    ASSERT_NE(root, nullptr) << p.root;
    ASSERT_NE(root->mParent, nullptr);
    const aiMatrix4x4& t = root->mParent->mTransformation;
    EXPECT_NEAR(t.a4, place.x, 0.006) << p.root;  // the summary's 2 decimals
    EXPECT_NEAR(t.b4, place.y, 1e-6) << p.root;
    EXPECT_NEAR(t.c4, place.z, 0.006) << p.root;
    const glm::dvec3 exact(t.a4, t.b4, t.c4);

    // Its variant exported alone, read by Assimp: the same joints, moved by the place, from
    // the offset on (its first pose held before, its last after).
    const std::string character = p.label.substr(0, p.label.find(' '));
    const std::string variant = p.label.substr(p.label.rfind(' ') + 1);
    const std::string single = dir + "/single_" + std::to_string(k) + ".glb";
    const auto e = runKine("export " + dir + "/library/" + character + "/door-fk/" + variant + ".json -o " + single);
    ASSERT_TRUE(e.status == 0 || (e.status == 1 && e.out.find("COLLISION") != std::string::npos)) << e.err;  // 1: a contact, said, file written
    Assimp::Importer alone;
    const aiScene* one = alone.ReadFile(single, 0);
    ASSERT_NE(one, nullptr) << alone.GetErrorString();
    const int oneFrames =
        static_cast<int>(std::lround(one->mAnimations[0]->mDuration / (one->mAnimations[0]->mTicksPerSecond > 0 ? one->mAnimations[0]->mTicksPerSecond : 1.0) / frameTime)) + 1;
    const auto world = kine::test::assimpWorld(one, oneFrames, frameTime);
    const int offset = static_cast<int>(std::lround(p.seconds / frameTime));
    ASSERT_LE(offset + oneFrames, frames);
    int compared = 0;
    for (const auto& [name, positions] : world) {
      if (name.rfind("Bip01", 0) != 0) continue;  // the joints, not the door scene
      const std::string crowdName = p.root + name.substr(5);
      const auto it = crowd.find(crowdName);
      ASSERT_NE(it, crowd.end()) << crowdName;
      for (int g = 0; g < frames; ++g) {
        const glm::dvec3 expected = positions[std::clamp(g - offset, 0, oneFrames - 1)] + exact;
        ASSERT_LT(glm::length(it->second[g] - expected), 1e-4) << crowdName << " at crowd frame " << g;
      }
      ++compared;
    }
    EXPECT_GT(compared, 20) << p.root;
  }

  std::string report;
  EXPECT_TRUE(validatorAccepts(dir + "/crowd.glb", report)) << report;

  // The MAXScript: one Biped per character, at its place, its root renamed as in the glTF.
  const std::string ms = slurpFile(dir + "/crowd.ms");
  std::size_t created = 0;
  for (std::size_t at = ms.find("biped.createNew"); at != std::string::npos; at = ms.find("biped.createNew", at + 1)) ++created;
  EXPECT_EQ(created, 8u);
  for (const Placed& p : placed) EXPECT_NE(ms.find("bip.controller.rootName = \"" + p.root + "\""), std::string::npos) << p.root;
  EXPECT_NE(ms.find("animationRange = interval 0 " + std::to_string(frames - 1) + "\n"), std::string::npos);
}

// three.js's reading of a file (tests/data/foreign/measure_three.mjs: GLTFLoader in node, no
// kine code), every node, with measure_three's `args` (--times, --animation).
nlohmann::json threeMeasures(const std::string& file, const std::string& args) {
  const std::string command = std::string(KINE_NODE) + " " + KINE_VALIDATOR + "/../../tests/data/foreign/measure_three.mjs " + file + " --nodes " + args;
  FILE* pipe = popen(command.c_str(), "r");
  std::string text;
  char buf[65536];
  std::size_t n;
  while (pipe && (n = fread(buf, 1, sizeof buf, pipe)) > 0) text.append(buf, n);
  if (pipe) pclose(pipe);
  return nlohmann::json::parse(text, nullptr, false);
}

// The same at the given times.
nlohmann::json threeReads(const std::string& file, const std::string& times) { return threeMeasures(file, "--times " + times); }

// The shot: each member opens a door of its own, the scene of the job that learned it, placed
// with it; three.js finds each member's knob at its place plus where the job's action.json says
// the knob is, and at the end swung away with the door. The MAXScript builds each door and
// swings it with the member's table. --no-scene leaves them out.
TEST(Crowd, EachMemberOpensItsOwnDoorAsThreeJsPlaysItAndNoSceneLeavesThemOut) {
  const std::string dir = learnedLibrary("scene", 1);
  const auto r = runKine("crowd " + dir + "/library -n 5 -o " + dir + "/shot.glb -o " + dir + "/shot.ms");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(", each with its own door, "), std::string::npos) << r.out;
  const std::vector<Placed> placed = placedLines(r.out);
  ASSERT_EQ(placed.size(), 5u) << r.out;
  std::string report;
  EXPECT_TRUE(validatorAccepts(dir + "/shot.glb", report)) << report;

  const nlohmann::json three = threeReads(dir + "/shot.glb", "0,30");
  ASSERT_TRUE(three.is_object() && three.contains("samples")) << three.dump().substr(0, 400);
  const auto knobAt = [&](int sample, const std::string& root) {
    for (const auto& j : three["samples"][sample]["joints"]) {
      if (j["name"].is_string() && j["name"] == root + " knob") return glm::dvec3(j["position"][0], j["position"][1], j["position"][2]);
    }
    ADD_FAILURE() << "no node " << root << " knob";
    return glm::dvec3(0.0);
  };
  const std::string ms = slurpFile(dir + "/shot.ms");
  for (const Placed& p : placed) {
    const std::string character = p.label.substr(0, p.label.find(' '));
    const nlohmann::json action = readJson(dir + "/library/" + character + "/door-fk/v1.json");
    const glm::dvec3 knob(action["scene"]["knob"][0], action["scene"]["knob"][1], action["scene"]["knob"][2]);
    const glm::dvec3 closed = knobAt(0, p.root), open = knobAt(1, p.root);
    EXPECT_LT(glm::length(closed - (knob + p.place)), 0.006) << p.root << ": the knob where the job had it, moved by the place";
    EXPECT_GT(glm::length(open - closed), 0.3) << p.root << ": the door swung open by the end";
    EXPECT_NEAR(open.y, closed.y, 1e-4) << p.root << ": about the vertical hinge";
    // The MAXScript: its boxes named after it, its door's hinge keyed by its kinePlay line.
    EXPECT_NE(ms.find("b = Box name:\"" + p.root + " door\""), std::string::npos) << p.root;
    EXPECT_NE(ms.find("kineHinge1 = Dummy name:\"" + p.root + " door hinge\""), std::string::npos) << p.root;
  }
  std::size_t plays = 0;
  for (std::size_t at = ms.find("\nkinePlay kineNodes "); at != std::string::npos; at = ms.find("\nkinePlay kineNodes ", at + 1)) {
    ++plays;
    const std::string line = ms.substr(at + 1, ms.find('\n', at + 1) - at - 1);
    EXPECT_NE(line.find(" hinges:#(kineHinge1) pivots:#(["), std::string::npos) << line;
  }
  EXPECT_EQ(plays, 5u);

  const auto bare = runKine("crowd " + dir + "/library -n 5 --no-scene -o " + dir + "/bare.glb -o " + dir + "/bare.ms");
  ASSERT_EQ(bare.status, 0) << bare.err;
  EXPECT_EQ(bare.out.find("own door"), std::string::npos) << bare.out;
  EXPECT_NE(bare.out.find("grid 1.50 m apart"), std::string::npos) << bare.out;
  EXPECT_EQ(slurpFile(dir + "/bare.glb").find("knob"), std::string::npos);
  EXPECT_EQ(slurpFile(dir + "/bare.ms").find("Box name:"), std::string::npos);
}

TEST(Crowd, TheSameSeedWritesTheSameBytesAndMorePlacesThanVariantsRepeatThemSaidSo) {
  const std::string dir = learnedLibrary("repeat", 1);
  const std::string lib = dir + "/library";
  ASSERT_EQ(runKine("crowd " + lib + " -n 4 --layout line -o " + dir + "/a.gltf").status, 0);
  ASSERT_EQ(runKine("crowd " + lib + " -n 4 --layout line -o " + dir + "/b.gltf").status, 0);
  EXPECT_EQ(slurpFile(dir + "/a.bin"), slurpFile(dir + "/b.bin"));
  std::string report;
  EXPECT_TRUE(validatorAccepts(dir + "/a.gltf", report)) << report;

  const auto r = runKine("crowd " + lib + " -n 11 -o " + dir + "/c.glb --max-offset 0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("11 characters but 8 variants in the library: characters 9 to 11 repeat the variants of characters 1 to 3"), std::string::npos)
      << r.err;
  const std::vector<Placed> placed = placedLines(r.out);
  ASSERT_EQ(placed.size(), 11u);
  for (int k = 8; k < 11; ++k) EXPECT_EQ(placed[k].label, placed[k - 8].label);
  for (const Placed& p : placed) EXPECT_EQ(p.seconds, 0.0);
}

// One rule bounds a crowd: its estimated memory to build and each file's estimated size
// under --max-memory (default 2G); a crowd over it is refused with the figures before anything
// is written (never std::bad_alloc); tests/formats/crowd_test.cc checks the estimates against
// the writers' real output.
TEST(Crowd, ACrowdOverMaxMemoryIsRefusedWithTheEstimateAndNothingWritten) {
  const std::string dir = learnedLibrary("large", 1);
  const std::string lib = dir + "/library";
  const auto both = runKine("crowd " + lib + " -n 1000 --max-memory 1M -o " + dir + "/c.glb -o " + dir + "/c.ms");
  EXPECT_EQ(both.status, 2) << both.err;
  EXPECT_NE(both.err.find("kine crowd: --max-memory: expected a crowd within 1 MB, got an estimated "), std::string::npos) << both.err;
  EXPECT_NE(both.err.find(" MB of memory, " + dir + "/c.glb about "), std::string::npos) << both.err;
  EXPECT_NE(both.err.find(dir + "/c.ms about "), std::string::npos) << both.err;
  EXPECT_NE(both.err.find("(1000 characters, "), std::string::npos) << both.err;
  EXPECT_EQ(both.err.find("bad_alloc"), std::string::npos) << both.err;
  EXPECT_FALSE(fs::exists(dir + "/c.glb"));
  EXPECT_FALSE(fs::exists(dir + "/c.ms"));
  // A MAXScript alone, a .gltf alone: the same rule.
  const auto ms = runKine("crowd " + lib + " -n 1000 --max-memory 1.5M -o " + dir + "/c.ms");
  EXPECT_EQ(ms.status, 2) << ms.err;
  EXPECT_NE(ms.err.find("expected a crowd within 2 MB"), std::string::npos) << ms.err;
  EXPECT_FALSE(fs::exists(dir + "/c.ms"));
  const auto gltf = runKine("crowd " + lib + " -n 1000 --max-memory 1M -o " + dir + "/c.gltf");
  EXPECT_EQ(gltf.status, 2) << gltf.err;
  EXPECT_FALSE(fs::exists(dir + "/c.gltf"));
  EXPECT_FALSE(fs::exists(dir + "/c.bin"));
  // Within the cap it is written, and says its sizes per character.
  const auto fits = runKine("crowd " + lib + " -n 40 --max-memory 500M -o " + dir + "/c.glb -o " + dir + "/c.ms");
  ASSERT_EQ(fits.status, 0) << fits.err;
  EXPECT_NE(fits.out.find("kine crowd: sizes: " + dir + "/c.glb "), std::string::npos) << fits.out;
  EXPECT_NE(fits.out.find(" KB per character)"), std::string::npos) << fits.out;
  EXPECT_NE(fits.out.find("of --max-memory 500 MB"), std::string::npos) << fits.out;
  // The option's own text: a size, from 1M.
  for (const char* bad : {"2X", "-5G", "100K", "G", "1e400"}) {
    const auto r = runKine("crowd " + lib + " -n 4 --max-memory=" + bad + " -o " + dir + "/d.glb");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--max-memory: expected a size from 1M to 1024T such as 2G or 500M, got '" + std::string(bad) + "'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/d.glb"));
  }
}

// Under memory pressure (the issue's `ulimit -v 1100000; kine crowd LIB -n 4000`), a GLB that
// exists is complete: its header's length is its size. Whether it fits is the machine's
// affair; a failure is said in words and leaves no file. (AddressSanitizer reserves terabytes
// of address space, so under it the limit would only measure ASan.)
TEST(Crowd, UnderMemoryPressureAGlbThatExistsIsComplete) {
  if (std::getenv("ASAN_OPTIONS") != nullptr) GTEST_SKIP() << "ulimit -v and AddressSanitizer do not mix";
  const std::string dir = learnedLibrary("pressure", 1);
  const std::string out = dir + "/c.glb", err = dir + "/err.txt";
  for (const char* limit : {"1100000", "400000"}) {
    std::filesystem::remove(out);
    const std::string command = std::string("ulimit -v ") + limit + "; exec " + KINE_BINARY + " crowd " + dir + "/library -n 4000 -o " + out +
                                " > /dev/null 2> " + err;
    const int raw = std::system(("sh -c '" + command + "'").c_str());
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    const std::string said = slurpFile(err);
    EXPECT_EQ(said.find("bad_alloc"), std::string::npos) << said;
    if (status != 0) {
      EXPECT_EQ(status == 1 || status == 2, true) << limit << ": " << status << " " << said;
      EXPECT_FALSE(fs::exists(out)) << limit << ": a file was left by a failed crowd";
      EXPECT_NE(said.find("kine crowd: "), std::string::npos) << said;
      continue;
    }
    const std::string glb = slurpFile(out);
    ASSERT_GE(glb.size(), 12u) << limit;
    const std::uint32_t length = static_cast<std::uint32_t>(static_cast<unsigned char>(glb[8])) | static_cast<std::uint32_t>(static_cast<unsigned char>(glb[9])) << 8 |
                                 static_cast<std::uint32_t>(static_cast<unsigned char>(glb[10])) << 16 |
                                 static_cast<std::uint32_t>(static_cast<unsigned char>(glb[11])) << 24;
    EXPECT_EQ(length, glb.size()) << limit << ": the GLB's header and its size disagree";
  }
}

// library.json goes through kine's JSON reader: a library damaged or edited by hand is exit 2,
// naming the file, the line and the column (and nothing is written).
TEST(Crowd, AHostileLibraryIsNamedAtItsLineAndColumn) {
  struct Case {
    const char* name;
    std::string text;  // "@" where the error must point
    std::string said;
  };
  const std::string head = "{\"format\": \"kine-crowd-library\", \"version\": 1,\n";
  const std::string entry = "{\"character\": \"a\", \"action\": \"door-fk\", \"variant\": 1, \"file\": \"a/door-fk/v1.json\", \"sha256\": \"00\"}";
  const Case cases[] = {
      {"does not parse", head + " \"entries\": [@}\n", "expected valid JSON, found a syntax error"},
      {"a key twice", head + " \"entries\": [],\n @\"entries\": []}\n", "expected each key once in an object, found \"entries\" again (first at 2:2)"},
      {"an entry that is not an object", head + " \"entries\": [\n   @7\n ]}\n", "entries[0]: expected an object with \"character\""},
      {"rigs that are not an object", head + " \"entries\": [" + entry + "],\n \"rigs\": @[]}\n", "expected \"rigs\" to be an object"},
      {"a rig without its hash", head + " \"entries\": [" + entry + "],\n \"rigs\": {\"a\": @{\"file\": \"a/character.glb\"}}}\n",
       "rigs.a: expected an object with \"file\" and \"sha256\""},
  };
  for (const Case& c : cases) {
    const std::string dir = work(std::string("hostile_library_") + std::to_string(&c - cases));
    const auto [text, at] = markedText(c.text);
    writeText(dir + "/library.json", text);
    const auto r = runKine("crowd " + dir + " -n 3 -o " + dir + "/out.glb");
    EXPECT_EQ(r.status, 2) << c.name << "\n" << r.err;
    EXPECT_NE(r.err.find(dir + "/library.json:" + at + ": " + c.said), std::string::npos) << c.name << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.glb")) << c.name;
  }
}

TEST(Crowd, BadInputIsExitTwoNamingTheFileOrOptionAndNothingIsWritten) {
  const std::string dir = learnedLibrary("bad", 1);
  const std::string lib = dir + "/library";
  const std::string out = dir + "/out.glb";
  auto refused = [&](const std::string& args, const std::string& said) {
    const auto r = runKine("crowd " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(said), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(dir + "/out.ms")) << args;
  };
  refused(lib + " -n 0 -o " + out, "--count: expected an integer from 1 to 10000, got 0");
  refused(lib + " -n 3 --layout circle -o " + out, "--layout");
  refused(lib + " -n 3 -o " + dir + "/out.fbx", "-o");
  refused(dir + "/nowhere -n 3 -o " + out, dir + "/nowhere/library.json");
  refused(lib + " -n 3 --action door-ik -o " + out, "--action");

  fs::create_directories(dir + "/empty");
  writeText(dir + "/empty/library.json", "{\"format\": \"kine-crowd-library\", \"version\": 1, \"entries\": []}\n");
  refused(dir + "/empty -n 3 -o " + out, dir + "/empty/library.json: expected at least one entry, found none");

  // A file of the index missing, or changed after the merge: named, and nothing written (the
  // MAXScript asked for beside the glTF neither).
  const nlohmann::json index = readJson(lib + "/library.json");
  const std::string second = lib + "/" + index["entries"][1]["file"].get<std::string>();
  const std::string bytes = slurpFile(second);
  writeText(second, bytes + " ");
  refused(lib + " -n 3 -o " + out + " -o " + dir + "/out.ms", second + ": expected the bytes library.json records");
  fs::remove(second);
  refused(lib + " -n 3 -o " + out + " -o " + dir + "/out.ms", second);
}

}  // namespace

namespace {

using kine_test::base64Decoded;

// A GLB's JSON chunk, parsed (independently of kine's reader).
nlohmann::json glbJson(const std::string& bytes) {
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return nullptr;
  const auto u32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) | static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 8 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 16 | static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3])) << 24;
  };
  return nlohmann::json::parse(bytes.substr(20, u32(12)), nullptr, false);
}

glm::dvec3 jointPosition(const nlohmann::json& joints, const std::string& name) {
  for (const auto& j : joints) {
    if (j["name"].is_string() && j["name"] == name) return glm::dvec3(j["position"][0], j["position"][1], j["position"][2]);
  }
  ADD_FAILURE() << "no node " << name;
  return glm::dvec3(0.0);
}

}  // namespace

// A library character from the user's textured glTF rig (tests/data/character, made by a Python
// generator independent of kine's writers) is in the crowd's glTF as that rig: three.js draws
// each of its members with the rig's own skinned mesh, skinned to the member's own copies of
// the joints, as tall as three.js draws the rig itself, at the member's place, and moving as
// `kine retarget ACTION --to RIG --contacts` moves the rig; the texture image is in the file
// once (the bytes the generator wrote), shared by the members; the validator finds no error;
// the MAXScript keeps a Biped for every member. A rig of bones alone stays its Biped's boxes.
TEST(Crowd, AMemberFromTheUsersTexturedRigIsThatRigWithItsMeshAndTexture) {
  const std::string dir = work("rig");
  const std::string data = std::string(KINE_VALIDATOR) + "/../../tests/data";
  const std::string rig = data + "/character/textured_character.glb";
  writeText(dir + "/manifest.json", "{\"characters\": [{\"name\": \"b1\", \"biped\": {\"height\": 1.6}}, {\"name\": \"tex\", \"file\": \"" + rig +
                                        "\"}, {\"name\": \"bones\", \"file\": \"" + data + "/bones_along_x.glb\"}], \"actions\": [{\"task\": \"door\", \"control\": \"fk\", \"scene\": \"" + data +
                                        "/scenes/near_door.json\"}], \"variants\": 2, \"seed\": 3}\n");
  ASSERT_EQ(runKine("batch plan " + dir + "/manifest.json -o " + dir + "/batch").status, 0);
  const auto run = runKine("batch run " + dir + "/batch");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  ASSERT_EQ(runKine("batch merge " + dir + "/batch -o " + dir + "/library").status, 0);
  const nlohmann::json index = readJson(dir + "/library/library.json");
  ASSERT_TRUE(index.contains("rigs") && index["rigs"].contains("tex")) << index.dump(1);
  EXPECT_EQ(slurpFile(dir + "/library/" + index["rigs"]["tex"]["file"].get<std::string>()), slurpFile(rig)) << "the rig copied whole";

  const auto r = runKine("crowd " + dir + "/library -n 6 --layout line --max-offset 0 -o " + dir + "/crowd.glb -o " + dir + "/crowd.ms");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::vector<Placed> placed = placedLines(r.out);
  ASSERT_EQ(placed.size(), 6u) << r.out;
  // A rig of bones alone (bones_along_x.glb: a skin, no mesh) has nothing to show: its members
  // are their Bipeds' boxes, as before, and that is said.
  EXPECT_NE(r.err.find("bones/character.glb has no mesh: bones is in the glTF as the Biped its jobs learned on"), std::string::npos) << r.err;
  std::string report;
  EXPECT_TRUE(validatorAccepts(dir + "/crowd.glb", report)) << report;

  // The texture: one image in the file, the generator's PNG, its bytes once in the whole file.
  const std::string bytes = slurpFile(dir + "/crowd.glb");
  const nlohmann::json json = glbJson(bytes);
  ASSERT_TRUE(json.is_object());
  const std::string png = base64Decoded(readJson(data + "/character/textured_character.truth.json")["image_png_base64"]);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(json["images"].size(), 1u);
  const std::size_t first = bytes.find(png);
  EXPECT_NE(first, std::string::npos) << "the rig's PNG is in the crowd";
  EXPECT_EQ(bytes.find(png, first + 1), std::string::npos) << "the rig's PNG is in the crowd once";
  ASSERT_EQ(json["textures"].size(), 1u);
  bool textured = false;
  for (const auto& m : json["materials"]) textured = textured || (m.contains("pbrMetallicRoughness") && m["pbrMetallicRoughness"].contains("baseColorTexture"));
  EXPECT_TRUE(textured);

  // three.js: the rig itself, and the crowd at rest and as it plays.
  const nlohmann::json input = threeMeasures(rig, "");
  ASSERT_TRUE(input.is_object() && input.contains("rest")) << input.dump().substr(0, 300);
  double inputBody = 0;
  glm::dvec3 inputCentre(0.0);
  for (const auto& m : input["rest"]["skinned_meshes"]) {
    if (m["name"] != "Body") continue;
    inputBody = m["height"];
    inputCentre = 0.5 * (glm::dvec3(m["min"][0], m["min"][1], m["min"][2]) + glm::dvec3(m["max"][0], m["max"][1], m["max"][2]));
  }
  ASSERT_GT(inputBody, 1.0);
  std::string times;
  int rigMembers = 0;
  for (std::size_t k = 0; k < placed.size(); ++k) {
    if (placed[k].label.rfind("tex ", 0) != 0) continue;
    ++rigMembers;
    for (double t : {0.0, 1.0, 2.0}) times += (times.empty() ? "" : ",") + std::to_string(placed[k].seconds + t);
  }
  ASSERT_EQ(rigMembers, 2) << r.out;
  const nlohmann::json crowd = threeMeasures(dir + "/crowd.glb", "--times " + times);
  ASSERT_TRUE(crowd.is_object() && crowd.contains("samples")) << crowd.dump().substr(0, 300);
  int sample = 0;
  for (std::size_t k = 0; k < placed.size(); ++k) {
    const Placed& p = placed[k];
    if (p.label.rfind("tex ", 0) != 0) continue;
    const std::string suffix = std::string(k + 1 < 10 ? "_0" : "_") + std::to_string(k + 1);
    // Its own skinned mesh over its own joints, as tall as the rig and at its place.
    const nlohmann::json* body = nullptr;
    for (const auto& m : crowd["rest"]["skinned_meshes"]) {
      if (m["name"] == std::string("Body") + suffix) body = &m;
    }
    ASSERT_NE(body, nullptr) << p.root << ": no skinned mesh Body" << suffix;
    EXPECT_NEAR((*body)["height"].get<double>(), inputBody, 0.01 * inputBody) << p.root;
    const glm::dvec3 centre = 0.5 * (glm::dvec3((*body)["min"][0], (*body)["min"][1], (*body)["min"][2]) +
                                     glm::dvec3((*body)["max"][0], (*body)["max"][1], (*body)["max"][2]));
    EXPECT_LT(glm::length(centre - (inputCentre + p.place)), 0.01) << p.root << ": at its place";
    const nlohmann::json& skin = json["skins"][(*body)["skin"].get<int>()];
    EXPECT_EQ(skin["joints"].size(), 25u);
    for (const auto& j : skin["joints"]) {
      const std::string name = json["nodes"][j.get<int>()]["name"];
      EXPECT_TRUE(name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) << p.root << ": joint " << name << " of another member";
    }
    // It moves as the rig retargeted alone moves, moved by its place and started at its offset.
    const std::string variant = p.label.substr(p.label.size() - 2);
    const std::string alone = dir + "/alone_" + variant + ".glb";
    const auto retarget = runKine("retarget " + dir + "/library/tex/door-fk/" + variant + ".json --to " + rig + " --contacts -o " + alone);
    ASSERT_EQ(retarget.status, 0) << retarget.err;
    const nlohmann::json solo = threeMeasures(alone, "--animation 'open door' --times 0,1,2");
    ASSERT_TRUE(solo.is_object() && solo.contains("samples")) << solo.dump().substr(0, 300);
    for (int s = 0; s < 3; ++s, ++sample) {
      for (const char* joint : {"mixamorig:Hips", "mixamorig:RightHand", "mixamorig:LeftFoot", "HairTip"}) {
        const glm::dvec3 inCrowd = jointPosition(crowd["samples"][sample]["joints"], std::string(joint) + suffix) - p.place;
        const glm::dvec3 own = jointPosition(solo["samples"][s]["joints"], joint);
        EXPECT_LT(glm::length(inCrowd - own), 0.002) << p.root << " " << joint << " at " << s << " s of its action";
      }
    }
  }
  for (std::size_t k = 0; k < placed.size(); ++k) {
    if (placed[k].label.rfind("bones ", 0) != 0) continue;
    const std::string body = std::string(k + 1 < 10 ? "body_0" : "body_") + std::to_string(k + 1);
    bool found = false;
    for (const auto& m : crowd["rest"]["skinned_meshes"]) found = found || m["name"] == body;
    EXPECT_TRUE(found) << placed[k].root << ": its Biped's boxes (" << body << ")";
  }
  // The MAXScript: a Biped for every member, the rig's as its job learned it.
  const std::string ms = slurpFile(dir + "/crowd.ms");
  std::size_t bipeds = 0;
  for (std::size_t at = ms.find("biped.createNew"); at != std::string::npos; at = ms.find("biped.createNew", at + 1)) ++bipeds;
  EXPECT_EQ(bipeds, 6u);
}
