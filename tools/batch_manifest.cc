#include "tools/batch_manifest.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>

#include "formats/bvh.h"
#include "formats/character_json.h"
#include "formats/input_error.h"
#include "formats/json_input.h"
#include "formats/scene_json.h"
#include "learn/trainer.h"
#include "tools/batch_hash.h"
#include "tools/character_file.h"

namespace kine::cli {

namespace {

using formats::InputError;
using formats::JsonDocument;
using formats::JsonNode;

constexpr std::array<std::pair<const char*, BatchTask>, 2> kTasks = {{{"door", BatchTask::kDoor}, {"grab", BatchTask::kGrab}}};

void checkKeys(const JsonNode& node, const std::vector<std::string>& allowed) {
  for (const std::string& key : node.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string names;
    for (const std::string& a : allowed) names += (names.empty() ? "" : ", ") + a;
    throw InputError(node[key].keyWhere() + ": expected one of " + names + " in " + (node.name().empty() ? "the file" : node.name()) +
                     ", found " + formats::describeJson(key));
  }
}

// A name that is also a folder name: letters, digits, '.', '_' and '-', not starting with '.'.
std::string readName(const JsonNode& node) {
  const std::string name = node.string();
  const bool ok = !name.empty() && name.size() <= 64 && name[0] != '.' &&
                  std::all_of(name.begin(), name.end(), [](char c) {
                    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
                  });
  if (!ok) node.fail("a name of 1 to 64 letters, digits, '.', '_' or '-' (not starting with '.'), used as a folder name", node.describe());
  return name;
}

// A file named relative to `folder`; it must exist now.
std::string readPath(const JsonNode& node, const std::string& folder, const std::string& what) {
  const std::string written = node.string();
  if (written.empty()) node.fail(what, node.describe());
  const std::filesystem::path p = written[0] == '/' ? std::filesystem::path(written) : std::filesystem::path(folder) / written;
  const std::string resolved = p.lexically_normal().string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(resolved, ec)) {
    node.fail(what + " (relative to " + folder + ")", node.describe() + ", which " +
                                                          (std::filesystem::exists(resolved, ec) ? "is not a regular file" : "does not exist"));
  }
  return resolved;
}

bool hasExtension(const std::string& path, std::initializer_list<const char*> extensions) {
  return std::any_of(extensions.begin(), extensions.end(), [&](const char* e) { return endsWith(path, e); });
}

BatchCharacter readCharacter(const JsonDocument& document, const JsonNode& node, const std::string& folder) {
  node.expectObject("a character: {\"name\": ..., and \"biped\": {...} or \"file\": \"rig.bvh\"}");
  checkKeys(node, {"name", "biped", "file", "units", "skin", "height"});
  BatchCharacter c;
  c.name = readName(node["name"]);
  c.entry = node.json();
  if (node.has("biped") == node.has("file")) {
    node.failPlain("a character with either \"biped\" (an object of Biped options) or \"file\" (a .json, .bvh, .gltf or .glb) for \"" +
                       node.name() + "\"",
                   node.has("biped") ? "both" : "neither");
  }
  if (node.has("biped")) {
    for (const char* key : {"units", "skin", "height"}) {
      if (node.has(key)) node[key].fail("no \"" + std::string(key) + "\" beside \"biped\" (it applies to a character \"file\")", node[key].describe());
    }
    c.biped = formats::readBipedJson(document, node["biped"]);
    return c;
  }
  const JsonNode file = node["file"];
  c.file = readPath(file, folder, "a character file (.json, .bvh, .gltf or .glb)");
  c.file_where = file.where() + ": \"" + file.name() + "\"";
  if (!hasExtension(c.file, {".json", ".bvh", ".gltf", ".glb"})) file.fail("a character file ending in .json, .bvh, .gltf or .glb", file.describe());
  if (const auto units = node.find("units")) {
    c.rig.units = units->string();
    try {
      formats::parseRigUnits(c.rig.units);
    } catch (const std::invalid_argument&) {
      units->fail("units of a BVH: m, cm, mm, in or metres per unit", units->describe());
    }
  }
  if (const auto skin = node.find("skin")) c.rig.skin = static_cast<int>(skin->integer(0, 1 << 20));
  if (const auto height = node.find("height")) c.height = height->real(0.5, 3.0, "metres");
  return c;
}

BatchAction readAction(const JsonNode& node, const std::string& folder) {
  node.expectObject("an action: {\"task\": \"door\", \"control\": \"fk\", \"scene\": \"room.json\"}");
  checkKeys(node, {"name", "task", "control", "scene", "epochs", "door", "arms"});
  BatchAction a;
  a.entry = node.json();
  const JsonNode task = node["task"];
  try {
    a.task = taskKindFromName(task.string());
  } catch (const std::invalid_argument& e) {
    throw InputError(task.where() + ": " + e.what() + " for \"" + task.name() + "\"");
  }
  if (const auto control = node.find("control")) {
    try {
      a.control = learn::parseControl(control->string());
    } catch (const std::invalid_argument&) {
      control->fail("fk, ik or fk6", control->describe());
    }
  }
  if (const auto door = node.find("door")) {
    try {
      a.door = learn::parseDoorModel(door->string());
    } catch (const std::invalid_argument&) {
      door->fail("external or markov", door->describe());
    }
  }
  if (const auto scene = node.find("scene")) a.scene = readPath(*scene, folder, "a scene file (kine-scene JSON)");
  if (const auto epochs = node.find("epochs")) a.epochs = static_cast<int>(epochs->integer(1, learn::kMaxEpochs));
  if (const auto arms = node.find("arms")) {
    const std::string v = arms->string();
    if (v != "knob" && v != "both") arms->fail("\"knob\" or \"both\"", arms->describe());
    a.both_arms = v == "both";
    if (a.both_arms && (a.task != BatchTask::kDoor || a.control == learn::Control::kIk)) {
      arms->failPlain("\"both\" only for the door task with fk or fk6 control", arms->describe());
    }
  }
  a.name = node.has("name") ? readName(node["name"])
                            : std::string(taskName(a.task)) + "-" + learn::controlName(a.control) + (a.both_arms ? "-both" : "");
  return a;
}

// Names are folder names, and file systems that ignore case (macOS's and Windows' by default)
// would make one folder of "Tall" and "tall": two names are the same when they are equal
// after ASCII lower-casing (names are ASCII, readName says so).
std::string folded(const std::string& name) {
  std::string out = name;
  for (char& c : out) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return out;
}

template <class T>
void checkUnique(const std::vector<T>& items, const JsonNode& list, const char* what) {
  std::map<std::string, std::size_t> seen;  // folded name -> the first entry with it
  const auto nameNode = [&](std::size_t i) {
    const JsonNode item = list[i];
    return item.has("name") ? item["name"] : item;
  };
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto [it, fresh] = seen.emplace(folded(items[i].name), i);
    if (fresh) continue;
    const std::size_t first = it->second;
    const JsonNode at = nameNode(i), before = nameNode(first);
    if (items[first].name == items[i].name) {
      at.fail(std::string("a name no other ") + what + " has (give each a different \"name\")",
              "\"" + items[i].name + "\" again (" + before.name() + " at " + before.where() + ")");
    }
    at.fail(std::string("a name no other ") + what + " has, case aside (their folders would be one on a file system that ignores case)",
            "\"" + items[i].name + "\" and \"" + items[first].name + "\" (" + before.name() + " at " + before.where() + ")");
  }
}

std::vector<BatchJob> expand(const BatchPlan& plan) {
  std::vector<BatchJob> jobs;
  for (std::size_t c = 0; c < plan.characters.size(); ++c) {
    for (std::size_t a = 0; a < plan.actions.size(); ++a) {
      for (int v = 1; v <= plan.variants; ++v) {
        BatchJob j;
        j.index = jobs.size();
        j.character = c;
        j.action = a;
        j.variant = v;
        j.seed = jobSeed(plan.seed, plan.characters[c].name, plan.actions[a].name, v);
        j.out = "jobs/" + plan.characters[c].name + "/" + plan.actions[a].name + "/v" + std::to_string(v);
        jobs.push_back(std::move(j));
      }
    }
  }
  return jobs;
}

// The parts a manifest and jobs.json share: characters, actions, variants and seed.
void readLists(const JsonDocument& document, const JsonNode& root, BatchPlan& plan) {
  const JsonNode characters = root["characters"];
  characters.expectArray("a list of characters");
  if (characters.size() == 0) characters.fail("at least one character", "an empty list");
  for (std::size_t i = 0; i < characters.size(); ++i) plan.characters.push_back(readCharacter(document, characters[i], plan.folder));
  checkUnique(plan.characters, characters, "character");
  const JsonNode actions = root["actions"];
  actions.expectArray("a list of actions");
  if (actions.size() == 0) actions.fail("at least one action", "an empty list");
  for (std::size_t i = 0; i < actions.size(); ++i) plan.actions.push_back(readAction(actions[i], plan.folder));
  checkUnique(plan.actions, actions, "action");
  if (const auto variants = root.find("variants")) plan.variants = static_cast<int>(variants->integer(1, learn::kMaxVariants));
  if (const auto seed = root.find("seed")) plan.seed = seed->unsignedInteger();
  const std::size_t count = plan.characters.size() * plan.actions.size() * static_cast<std::size_t>(plan.variants);
  if (count > kMaxBatchJobs) {
    root.failPlain("at most " + std::to_string(kMaxBatchJobs) + " jobs (characters x actions x variants)", std::to_string(count));
  }
  plan.jobs = expand(plan);
}

template <class Read>
auto guarded(const std::string& path, Read read) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": expected a valid file, found an error (" + formats::describeJson(e.what()) + ")");
  }
}

}  // namespace

BatchTask taskKindFromName(const std::string& name) {
  std::string names;
  for (const auto& [n, task] : kTasks) {
    if (name == n) return task;
    names += (names.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("expected a task, one of " + names + ", found '" + name + "'");
}

const char* taskName(BatchTask task) {
  for (const auto& [n, t] : kTasks) {
    if (t == task) return n;
  }
  return "?";
}

std::uint64_t jobSeed(std::uint64_t base, const std::string& character, const std::string& action, int variant) {
  const auto d = Sha256().add("kine batch seed\n").add(character).add("\n").add(action).add("\n").add(std::to_string(variant)).digest();
  std::uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | d[static_cast<std::size_t>(i)];
  return base + h;  // wraps, as unsigned arithmetic does
}

BatchPlan readManifest(const std::string& path) {
  return guarded(path, [&] {
    const JsonDocument document(path);
    const JsonNode root = document.root();
    root.expectObject("a kine batch manifest: {\"characters\": [...], \"actions\": [...], \"variants\": 3, \"seed\": 1}");
    checkKeys(root, {"format", "version", "characters", "actions", "variants", "seed"});
    if (const auto format = root.find("format"); format && format->string() != "kine-batch") format->fail("\"kine-batch\"", format->describe());
    if (const auto version = root.find("version")) version->integer(1, kBatchFormatVersion);
    BatchPlan plan;
    plan.manifest = std::filesystem::absolute(path).lexically_normal().string();
    plan.folder = std::filesystem::path(plan.manifest).parent_path().string();
    readLists(document, root, plan);
    // Every file read once now, so that a bad one is said before any job runs.
    for (const BatchCharacter& c : plan.characters) {
      if (!c.file.empty()) loadBatchCharacter(c);
    }
    const JsonNode actions = root["actions"];
    for (std::size_t i = 0; i < plan.actions.size(); ++i) {
      if (plan.actions[i].scene.empty()) continue;
      const JsonNode scene = actions[i]["scene"];
      try {
        formats::readSceneFile(plan.actions[i].scene);
      } catch (const std::exception& e) {
        throw InputError(scene.where() + ": \"" + scene.name() + "\": " + e.what());
      }
    }
    return plan;
  });
}

std::string jobsFilePath(const std::string& dir) { return dir + "/jobs.json"; }

nlohmann::ordered_json planToJson(const BatchPlan& plan) {
  nlohmann::ordered_json j;
  j["format"] = "kine-batch-jobs";
  j["version"] = kBatchFormatVersion;
  j["kine"] = KINE_VERSION;
  j["manifest"] = plan.manifest;
  j["folder"] = plan.folder;
  j["seed"] = plan.seed;
  j["variants"] = plan.variants;
  j["characters"] = nlohmann::ordered_json::array();
  for (const BatchCharacter& c : plan.characters) j["characters"].push_back(nlohmann::ordered_json::parse(c.entry.dump()));
  j["actions"] = nlohmann::ordered_json::array();
  for (const BatchAction& a : plan.actions) j["actions"].push_back(nlohmann::ordered_json::parse(a.entry.dump()));
  j["jobs"] = nlohmann::ordered_json::array();
  for (const BatchJob& job : plan.jobs) {
    j["jobs"].push_back({{"index", job.index},
                         {"character", plan.characters[job.character].name},
                         {"action", plan.actions[job.action].name},
                         {"variant", job.variant},
                         {"seed", job.seed},
                         {"out", job.out}});
  }
  return j;
}

BatchPlan readJobsFile(const std::string& dir) {
  const std::string path = jobsFilePath(dir);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path + ": expected the jobs of a batch, found no such file (write it with kine batch plan MANIFEST -o " + dir + ")");
  }
  return guarded(path, [&] {
    const JsonDocument document(path);
    const JsonNode root = document.root();
    root.expectObject("the jobs of a batch (kine batch plan writes them)");
    checkKeys(root, {"format", "version", "kine", "manifest", "folder", "seed", "variants", "characters", "actions", "jobs"});
    if (const JsonNode format = root["format"]; format.string() != "kine-batch-jobs") format.fail("\"kine-batch-jobs\"", format.describe());
    root["version"].integer(1, kBatchFormatVersion);
    BatchPlan plan;
    plan.manifest = root["manifest"].string();
    plan.folder = root["folder"].string();
    readLists(document, root, plan);
    // The list of jobs is the expansion of the rest: one edited by hand is refused, not guessed at.
    const JsonNode jobs = root["jobs"];
    const nlohmann::ordered_json expected = planToJson(plan)["jobs"];
    if (nlohmann::json(expected) != jobs.json()) {
      jobs.failPlain("the jobs that its characters, actions, variants and seed expand into (rerun kine batch plan)", "another list");
    }
    return plan;
  });
}

std::string canonicalEntry(const BatchPlan& plan, const BatchJob& job) {
  const nlohmann::json entry = {{"character", plan.characters[job.character].entry},
                                {"action", plan.actions[job.action].entry},
                                {"variant", job.variant},
                                {"seed", job.seed}};
  return entry.dump();
}

std::string jobName(const BatchPlan& plan, const BatchJob& job) {
  return plan.characters[job.character].name + "/" + plan.actions[job.action].name + "/v" + std::to_string(job.variant);
}

BipedOptions loadBatchCharacter(const BatchCharacter& character, std::vector<std::string>* notes) {
  if (character.biped) return *character.biped;
  try {
    return loadCharacter(character.file, character.rig, character.height, notes);
  } catch (const std::exception& e) {
    throw InputError(character.file_where + ": " + e.what());
  }
}

}  // namespace kine::cli
