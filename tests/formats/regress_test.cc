// Fuzz findings kept as regression tests: every file in tests/data/regress/<reader>/ is read
// with that reader, which must accept it or reject it with formats::InputError or
// std::invalid_argument; never crash, hang, or throw anything else. The folder names are the
// fuzz targets' (tools/fuzz): bvh, gltf, action_json, character_json, scene_json. Inputs that
// still crash today are registered disabled in tests/CMakeLists.txt (KINE_REGRESS_KNOWN).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include "formats/action_task.h"
#include "formats/bvh.h"
#include "formats/character_json.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "formats/scene_json.h"

namespace kine::formats {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressFolder = fs::path(KINE_TEST_DATA) / "regress";
const std::set<std::string> kReaders = {"bvh", "gltf", "action_json", "character_json", "scene_json"};

struct RegressCase {
  std::string reader;  // the folder's name
  fs::path file;
};

// Names the case in test listings ("gltf/child-index-past-end.glb"), not as raw bytes.
void PrintTo(const RegressCase& c, std::ostream* os) { *os << c.reader << "/" << c.file.filename().string(); }

std::vector<RegressCase> allCases() {
  std::vector<RegressCase> cases;
  std::error_code ec;
  for (const auto& folder : fs::directory_iterator(kRegressFolder, ec)) {
    if (!folder.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(folder.path()))
      if (file.is_regular_file()) cases.push_back({folder.path().filename().string(), file.path()});
  }
  std::sort(cases.begin(), cases.end(), [](const RegressCase& a, const RegressCase& b) { return a.file < b.file; });
  return cases;
}

// "gltf/oob-joint.glb" becomes "gltf_oob_joint_glb" (test names take letters, digits and _).
std::string caseName(const testing::TestParamInfo<RegressCase>& info) {
  std::string name = info.param.reader + "_" + info.param.file.filename().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void readWith(const RegressCase& c) {
  const std::string path = c.file.string();
  if (c.reader == "bvh") {
    (void)toAnimation(parseBvh(readAll(c.file), c.file.filename().string()));
  } else if (c.reader == "gltf") {
    (void)readGltf(path);  // .glb or .gltf by the file's extension, as the CLI does
  } else if (c.reader == "action_json") {
    (void)loadAction(path);
  } else if (c.reader == "character_json") {
    (void)readBipedJson(path);
  } else if (c.reader == "scene_json") {
    (void)readSceneJson(path);
  }
}

class RegressInput : public testing::TestWithParam<RegressCase> {};

TEST_P(RegressInput, IsReadOrRejectedWithAnInputError) {
  const RegressCase& c = GetParam();
  try {
    readWith(c);
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << c.file << ": expected success, InputError or std::invalid_argument, got " << typeid(e).name() << ": "
                  << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Regress, RegressInput, testing::ValuesIn(allCases()), caseName);

TEST(RegressFolders, EachIsNamedAfterAReader) {
  std::error_code ec;
  ASSERT_TRUE(fs::is_directory(kRegressFolder, ec)) << kRegressFolder;
  for (const auto& folder : fs::directory_iterator(kRegressFolder)) {
    if (!folder.is_directory()) continue;
    EXPECT_TRUE(kReaders.count(folder.path().filename().string())) << folder.path() << " matches no reader";
  }
}

}  // namespace
}  // namespace kine::formats
