// `kine crowd LIBRARY -n N -o crowd.glb [-o crowd.ms]`: N characters from a library of batch
// results (kine batch merge) placed on a grid or along a line, each playing a variant of its
// own where the library has enough, started at seeded time offsets; written as one glTF scene
// and/or one MAXScript (docs/batch.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include "formats/action_json.h"
#include "formats/atomic_file.h"
#include "formats/crowd_gltf.h"
#include "formats/crowd_maxscript.h"
#include "formats/detail/input_file.h"
#include "formats/detail/json_text.h"
#include "formats/input_error.h"
#include "learn/bake.h"
#include "tools/batch_hash.h"
#include "tools/batch_merge.h"
#include "tools/commands.h"
#include "tools/output_path.h"

namespace kine::cli {

namespace {

struct CrowdArgs {
  std::string library, layout = "grid", action;
  std::vector<std::string> outs;
  int count = 0;
  float spacing = 1.5f, max_offset = 1.0f, fps = 30.0f;
  std::uint64_t seed = 1;
};

struct LibraryEntry {
  std::string character, action, file;
  int variant = 1;
  std::string sha256;
  std::string label() const { return character + " " + action + " v" + std::to_string(variant); }
};

// LIBRARY/library.json, checked: every entry's keys typed, its file inside the library.
std::vector<LibraryEntry> readLibrary(const std::string& library, const std::string& onlyAction) {
  const std::string path = library + "/" + kLibraryIndexName;
  const std::string text = formats::detail::readText(path);
  const nlohmann::json j = formats::detail::parseJson(text, path);  // positions, duplicate keys
  if (!j.is_object() || j.value("format", "") != "kine-crowd-library") {
    throw formats::InputError(path + ": expected \"format\": \"kine-crowd-library\" (kine batch merge's index), found another file");
  }
  if (j.value("version", 0) != 1) throw formats::InputError(path + ": expected \"version\": 1, found " + j.value("version", nlohmann::json()).dump());
  if (!j.contains("entries") || !j["entries"].is_array()) throw formats::InputError(path + ": expected a list \"entries\", found none");
  std::vector<LibraryEntry> entries;
  for (std::size_t k = 0; k < j["entries"].size(); ++k) {
    const nlohmann::json& e = j["entries"][k];
    const std::string where = path + ": entries[" + std::to_string(k) + "]";
    if (!e.is_object() || !e.contains("character") || !e["character"].is_string() || !e.contains("action") || !e["action"].is_string() ||
        !e.contains("variant") || !e["variant"].is_number_integer() || !e.contains("file") || !e["file"].is_string() || !e.contains("sha256") ||
        !e["sha256"].is_string()) {
      throw formats::InputError(where + ": expected an object with \"character\", \"action\", \"variant\", \"file\" and \"sha256\", found " + e.dump());
    }
    LibraryEntry le{e["character"], e["action"], e["file"], e["variant"].get<int>(), e["sha256"]};
    const std::filesystem::path file(le.file);
    if (file.is_absolute() || le.file.find("..") != std::string::npos) {
      throw formats::InputError(where + ": expected a \"file\" inside the library, found \"" + le.file + "\"");
    }
    if (onlyAction.empty() || le.action == onlyAction) entries.push_back(le);
  }
  if (entries.empty()) {
    throw formats::InputError(path + (onlyAction.empty() ? ": expected at least one entry, found none (an empty library)"
                                                         : ": expected an entry of the action '" + onlyAction + "' (--action), found none"));
  }
  return entries;
}

// The order places take entries in: each character's first entry (characters in library order),
// then each one's second, ...: neighbours are different bodies, and N places play N different
// variants whenever the library has N.
std::vector<std::size_t> interleaved(const std::vector<LibraryEntry>& entries) {
  std::vector<std::string> characters;
  std::map<std::string, std::vector<std::size_t>> byCharacter;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (!byCharacter.count(entries[k].character)) characters.push_back(entries[k].character);
    byCharacter[entries[k].character].push_back(k);
  }
  std::vector<std::size_t> order;
  for (std::size_t round = 0; order.size() < entries.size(); ++round) {
    for (const std::string& c : characters) {
      if (round < byCharacter[c].size()) order.push_back(byCharacter[c][round]);
    }
  }
  return order;
}

// Place k of n: a grid of ceil(sqrt(n)) columns along X, rows behind one another along -Z (the
// characters face and walk +Z), or one line along X; centred on the origin, on the ground.
glm::vec3 placeOf(int k, int n, const std::string& layout, float spacing) {
  if (layout == "line") return {(static_cast<float>(k) - 0.5f * static_cast<float>(n - 1)) * spacing, 0.0f, 0.0f};
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns - 1) / columns;
  const int row = k / columns, column = k % columns;
  return {(static_cast<float>(column) - 0.5f * static_cast<float>(columns - 1)) * spacing, 0.0f,
          -(static_cast<float>(row) - 0.5f * static_cast<float>(rows - 1)) * spacing};
}

std::string number2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v + 0.0);  // no "-0.00"
  return buf;
}

// Max names the Bipeds of one scene Bip001, Bip002, ...: so does the crowd (which kine's role
// mapping reads as Biped names, as it reads Bip01); another root name gets "_K".
std::string crowdRootName(const std::string& root, int k) {
  const bool bip = root.size() > 3 && root.rfind("Bip", 0) == 0 && root.find_first_not_of("0123456789", 3) == std::string::npos;
  char buf[16];
  std::snprintf(buf, sizeof buf, bip ? "%03d" : "%d", k);
  return bip ? "Bip" + std::string(buf) : root + "_" + buf;
}

const std::vector<std::string> kCrowdFormats = {"glb", "gltf", "ms"};

// The largest crowd files written: the glTF is built in memory (about three times its data),
// and 3ds Max reads a script whole.
constexpr std::uint64_t kCrowdGltfLimitBytes = std::uint64_t{1} << 30;
constexpr std::uint64_t kCrowdMaxScriptLimitBytes = std::uint64_t{4} << 30;

}  // namespace

Runner addCrowdCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("crowd", "Place N characters from a library (kine batch merge) and write them as one glTF scene and/or one MAXScript");
  auto a = std::make_shared<CrowdArgs>();
  cmd->add_option("library", a->library, "The library folder (kine batch merge's -o)")->required();
  cmd->add_option("-n,--count", a->count, "Characters to place, 1 to 10000")->required()->check(integerIn(1, 10000));
  cmd->add_option("-o,--out", a->outs, "Output: .glb or .gltf (one glTF scene), .ms (one MAXScript); give -o twice for both")->required();
  cmd->add_option("--layout", a->layout, "grid (rows along -Z) or line (along X)")->check(CLI::IsMember({"grid", "line"}))->capture_default_str();
  cmd->add_option("--spacing", a->spacing, "Metres between neighbours, 0.1 to 100")->check(numberIn(0.1, 100, true, true, "metres"))->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the time offsets")->check(unsigned64())->capture_default_str();
  cmd->add_option("--max-offset", a->max_offset, "Each character starts at a seeded offset from 0 to this many seconds, [0, 60]")
      ->check(numberIn(0, 60, true, true, "seconds"))
      ->capture_default_str();
  cmd->add_option("--fps", a->fps, "Frames per second of the bake, 1 to 1000")->check(numberIn(1, 1000, true, true, "frames per second"))->capture_default_str();
  cmd->add_option("--action", a->action, "Only the library's entries of this action (default: every entry)");
  return [a]() {
    // Every check and every read before the first byte is written.
    std::vector<std::pair<std::string, std::string>> outputs;  // path, format
    std::vector<std::string> written;
    bool gltf = false, ms = false;
    for (const std::string& out : a->outs) {
      const std::string format = checkOutputFormat("-o", out, "", kCrowdFormats);
      if (format == "ms" ? ms : gltf) throw std::invalid_argument("-o: expected at most one glTF and one MAXScript output, got '" + out + "' as well");
      (format == "ms" ? ms : gltf) = true;
      outputs.push_back({out, format});
      for (const std::string& f : filesWritten(out, format)) written.push_back(f);
    }
    const std::vector<LibraryEntry> entries = readLibrary(a->library, a->action);
    std::vector<std::string> inputs = {a->library + "/" + kLibraryIndexName};
    for (const LibraryEntry& e : entries) inputs.push_back(a->library + "/" + e.file);
    checkOutputsAreNotInputs("-o", written, inputs);

    const std::vector<std::size_t> order = interleaved(entries);
    const int n = a->count;
    const std::size_t used = std::min<std::size_t>(static_cast<std::size_t>(n), order.size());
    // Each entry used is read, checked against the bytes the index recorded, and baked once.
    std::map<std::size_t, std::size_t> loadedOf;
    std::vector<formats::LoadedAction> actions;
    std::vector<MotionClip> clips;
    std::vector<std::string> collisions;
    actions.reserve(used);
    clips.reserve(used);
    learn::BakeOptions bake;
    bake.fps = a->fps;
    for (std::size_t k = 0; k < used; ++k) {
      const LibraryEntry& e = entries[order[k]];
      const std::string path = a->library + "/" + e.file;
      const std::string bytes = formats::detail::readText(path);
      if (sha256Hex(bytes) != e.sha256) {
        throw formats::InputError(path + ": expected the bytes library.json records (sha256 " + e.sha256 + "), found others (changed after kine batch merge?)");
      }
      actions.push_back(formats::readActionJson(path));
      learn::BakeReport report;
      clips.push_back(learn::bakeRecorded(*actions.back().task, actions.back().recorded, bake, &report));
      if (report.first_collision_frame >= 0) collisions.push_back(e.label() + ": collision at frame " + std::to_string(report.first_collision_frame));
      loadedOf[order[k]] = k;
    }

    // Places, variants and offsets. The offsets are whole frames, from the seed alone.
    std::mt19937_64 rng(a->seed);
    const int maxOffset = static_cast<int>(std::lround(a->max_offset * a->fps));
    std::vector<formats::CrowdMember> crowd;
    for (int k = 0; k < n; ++k) {
      const std::size_t slot = static_cast<std::size_t>(k) % order.size();
      const std::size_t loaded = loadedOf.at(order[slot]);
      formats::CrowdMember m;
      m.skeleton = &actions[loaded].task->skeleton();
      m.clip = &clips[loaded];
      m.biped = actions[loaded].character;
      m.label = entries[order[slot]].label();
      m.root_name = crowdRootName(m.skeleton->name(0), k + 1);
      m.place = placeOf(k, n, a->layout, a->spacing);
      m.offset_frames = maxOffset > 0 ? static_cast<int>(rng() % static_cast<std::uint64_t>(maxOffset + 1)) : 0;
      crowd.push_back(m);
    }

    // The files' sizes, known before they are made: a crowd too large for memory (or for 3ds
    // Max) is refused with its figure rather than met by std::bad_alloc halfway through.
    const auto megabytes = [](std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; };
    const std::string smaller = ": fewer characters (-n), a lower --fps or a smaller --max-offset";
    for (const auto& [out, format] : outputs) {
      const bool maxScript = format == "ms";
      const std::uint64_t estimate = maxScript ? formats::estimateCrowdMaxScriptBytes(crowd) : formats::estimateCrowdGltfBytes(crowd);
      const std::uint64_t limit = maxScript ? kCrowdMaxScriptLimitBytes : kCrowdGltfLimitBytes;
      if (estimate > limit) {
        throw std::invalid_argument("-o " + out + ": expected a crowd of at most " + megabytes(limit) + (maxScript ? " of MAXScript" : " of glTF data") +
                                    ", got about " + megabytes(estimate) + " (" + std::to_string(n) + " characters, " +
                                    std::to_string(formats::crowdFrameCount(crowd)) + " frames)" + smaller);
      }
    }
    std::vector<formats::FileContents> files;
    std::string maxScriptOut;
    for (const auto& [out, format] : outputs) {
      if (format == "ms") {
        maxScriptOut = out;  // streamed below, one character at a time
        continue;
      }
      formats::GltfWriteOptions o;
      o.binary = format == "glb";
      o.generator = std::string("kine ") + KINE_VERSION;
      const std::string target = formats::resolveOutputPath(out);
      const formats::GltfBytes bytes = formats::crowdGltfBytes(crowd, target, o);
      if (!o.binary) files.push_back({(std::filesystem::path(target).parent_path() / bytes.bin_name).string(), bytes.bin});
      files.push_back({out, bytes.main});
    }
    if (files.size() == 1) formats::writeFileAtomically(files[0].path, files[0].contents);  // a device is written through
    else if (!files.empty()) formats::writeFilesAtomically(files);
    files.clear();
    if (!maxScriptOut.empty()) {
      const std::string title = "kine crowd of " + std::to_string(n) + " characters";
      formats::writeFileAtomically(maxScriptOut, [&](std::ostream& out) { formats::writeCrowdMaxScript(out, crowd, title); });
    }

    const int frames = formats::crowdFrameCount(crowd);
    std::cout << "kine crowd: " << n << " characters (" << used << " different variants of " << entries.size() << " in " << a->library << "), "
              << a->layout << " " << number2(a->spacing) << " m apart, " << frames << " frames at " << a->fps << " fps ("
              << number2((frames - 1) / static_cast<double>(a->fps)) << " s):";
    for (const auto& [out, format] : outputs) std::cout << " " << out;
    std::cout << "\n";
    for (int k = 0; k < n; ++k) {
      const formats::CrowdMember& m = crowd[k];
      std::cout << "  " << m.root_name << ": " << m.label << " at (" << number2(m.place.x) << ", " << number2(m.place.z) << "), from "
                << number2(m.offset_frames / static_cast<double>(a->fps)) << " s\n";
    }
    if (static_cast<std::size_t>(n) > order.size()) {
      std::cerr << "kine crowd: " << n << " characters but " << order.size() << " variants in the library: characters " << order.size() + 1 << " to "
                << n << " repeat the variants of characters 1 to " << n - order.size() << " in turn (each at its own place and offset)\n";
    }
    // The crowd has no door, so a variant's baked contact with its own scene is a note here;
    // kine export of that variant reports it (exit 1).
    for (const std::string& c : collisions) std::cerr << "kine crowd: note: " << c << " in its own scene (not part of the crowd)\n";
    return kExitOk;
  };
}

}  // namespace kine::cli
