#include "tools/batch_merge.h"

#include <cctype>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "formats/json_input.h"
#include "tools/batch_hash.h"
#include "tools/batch_lock.h"
#include "tools/batch_manifest.h"
#include "tools/batch_run.h"
#include "tools/commands.h"

namespace kine::cli {

namespace {

bool endsWithLower(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (std::size_t k = 0; k < tail.size(); ++k) {
    if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + k])) != tail[k]) return false;
  }
  return true;
}

// A character from a glTF rig comes into the library whole, so kine crowd can show it with its
// own meshes and textures: CHARACTER/character.glb, or CHARACTER/character.gltf with the
// buffers and images it names beside it (their relative paths kept). Paths relative to LIBRARY.
std::vector<std::pair<std::string, std::string>> rigCopy(const BatchCharacter& c) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string bytes = formats::readText(c.file);
  if (endsWithLower(c.file, ".glb")) {
    out.push_back({c.name + "/character.glb", bytes});
    return out;
  }
  out.push_back({c.name + "/character.gltf", bytes});
  const nlohmann::json j = formats::parseJson(bytes, c.file);  // an edited file: file:line:column
  for (const char* list : {"buffers", "images"}) {
    if (!j.contains(list) || !j[list].is_array()) continue;
    for (const nlohmann::json& item : j[list]) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"];
      if (uri.rfind("data:", 0) == 0) continue;
      const std::string bytesOf = formats::readGltfExternalFile(c.file, uri, std::string(list) + "' URI");
      out.push_back({c.name + "/" + std::filesystem::path(formats::percentDecoded(uri)).lexically_normal().generic_string(), bytesOf});
    }
  }
  return out;
}

}  // namespace

int mergeBatch(const std::string& dir, const std::string& library) {
  // No run may change the jobs' files while they are checked and copied.
  std::error_code folderError;
  BatchLock lock;
  if (std::filesystem::is_directory(dir, folderError)) {
    lock = BatchLock::take(batchLockPath(dir), BatchLock::Mode::kExclusive,
                           "a kine batch run is using " + dir + "; nothing was merged (merge when it has ended)", /*read_only_ok=*/true);
  }
  const BatchPlan plan = readJobsFile(dir);
  std::vector<BatchJobState> states = batchJobStates(dir, plan);
  nlohmann::ordered_json index;
  index["format"] = "kine-crowd-library";
  index["version"] = 1;
  index["kine"] = KINE_VERSION;
  index["batch"] = std::filesystem::absolute(dir).lexically_normal().string();
  index["characters"] = nlohmann::ordered_json::array();
  for (const BatchCharacter& c : plan.characters) index["characters"].push_back(c.name);
  // Characters from glTF rigs: their files copied, with the skin kine read of them.
  std::vector<formats::FileContents> rigFiles;
  nlohmann::ordered_json rigs = nlohmann::ordered_json::object();
  for (const BatchCharacter& c : plan.characters) {
    if (c.file.empty() || !(endsWithLower(c.file, ".glb") || endsWithLower(c.file, ".gltf"))) continue;
    const std::vector<std::pair<std::string, std::string>> copy = rigCopy(c);
    nlohmann::ordered_json rig = {{"file", copy.front().first}, {"sha256", sha256Hex(copy.front().second)}, {"source", c.file}};
    if (c.rig.skin >= 0) rig["skin"] = c.rig.skin;
    rigs[c.name] = rig;
    for (const auto& [rel, bytes] : copy) rigFiles.push_back({library + "/" + rel, bytes});
  }
  index["actions"] = nlohmann::ordered_json::array();
  for (const BatchAction& a : plan.actions) index["actions"].push_back(a.name);
  nlohmann::ordered_json entries = nlohmann::ordered_json::array(), leftOut = nlohmann::ordered_json::array();
  std::vector<formats::FileContents> files;
  std::vector<std::string> notDone;
  for (const BatchJob& job : plan.jobs) {
    BatchJobState& st = states[job.index];
    const std::string name = jobName(plan, job);
    // The copy, and the bytes it records, are of the action.json the marker vouches for: read
    // once, and checked against the marker's hash again (whatever changed it since the check).
    const std::string source = dir + "/" + job.out + "/action.json";
    std::string bytes;
    if (st.kind == BatchJobState::kDone) {
      try {
        bytes = formats::readText(source);
      } catch (const std::exception&) {
        bytes.clear();
      }
      if (sha256Hex(bytes) != st.action_sha256) {
        st.kind = BatchJobState::kPending;
        st.outputs_problem = job.out + "/action.json has changed since the job ran (its SHA-256 is not the one its marker records)";
      }
    }
    if (st.kind != BatchJobState::kDone) {
      const std::string state = st.kind == BatchJobState::kFailed ? "failed" : "pending";
      nlohmann::ordered_json e = {{"job", job.index}, {"name", name}, {"state", state}};
      if (st.kind == BatchJobState::kFailed) e["result"] = st.result;
      if (!st.outputs_problem.empty()) e["outputs_problem"] = st.outputs_problem;
      leftOut.push_back(e);
      notDone.push_back("job " + std::to_string(job.index) + " " + name + ": " +
                        (st.kind == BatchJobState::kFailed ? st.result : "pending" + pendingReason(st)));
      continue;
    }
    const BatchCharacter& c = plan.characters[job.character];
    const BatchAction& a = plan.actions[job.action];
    const std::string file = c.name + "/" + a.name + "/v" + std::to_string(job.variant) + ".json";
    files.push_back({library + "/" + file, bytes});
    entries.push_back({{"character", c.name},
                       {"action", a.name},
                       {"variant", job.variant},
                       {"file", file},
                       {"solution_length", st.solution_length},
                       {"sha256", sha256Hex(bytes)},
                       {"inputs_hash", st.inputs_hash},
                       {"job", job.index},
                       {"seed", job.seed}});
  }
  if (entries.empty()) {
    throw formats::InputError(jobsFilePath(dir) + ": expected at least one finished job to merge, found none of " + std::to_string(plan.jobs.size()) +
                              " done (run kine batch run " + dir + " first)");
  }
  if (!rigs.empty()) index["rigs"] = rigs;
  index["entries"] = entries;
  files.insert(files.begin(), rigFiles.begin(), rigFiles.end());
  index["left_out"] = leftOut;
  const std::string indexPath = library + "/" + kLibraryIndexName;
  files.push_back({indexPath, index.dump(2) + "\n"});  // last: a library is only there once its copies are
  std::error_code ec;
  for (const formats::FileContents& f : files) {
    std::filesystem::create_directories(std::filesystem::path(f.path).parent_path(), ec);
    if (ec) throw OutputError("cannot write to " + std::filesystem::path(f.path).parent_path().string() + ": " + ec.message());
  }
  formats::writeFilesAtomically(files);
  const auto plural = [](std::size_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); };
  std::cout << "kine batch merge: " << entries.size() << " of " << plural(plan.jobs.size(), "job") << " (" << plural(plan.characters.size(), "character")
            << " x " << plural(plan.actions.size(), "action") << " x " << plural(static_cast<std::size_t>(plan.variants), "variant") << ") in "
            << indexPath << "\n";
  for (const std::string& n : notDone) std::cerr << "kine batch merge: left out " << n << "\n";
  return notDone.empty() ? kExitOk : kExitFailed;
}

}  // namespace kine::cli
