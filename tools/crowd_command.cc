// `kine crowd LIBRARY -n N -o crowd.glb [-o crowd.ms]`: N characters from a library of batch
// results (kine batch merge) placed on a grid or along a line, each playing a variant of its
// own where the library has enough, each with its own door scene (unless --no-scene), started
// at seeded time offsets; bounded by --max-memory; written as one glTF scene and/or one
// MAXScript (docs/batch.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/crowd_gltf.h"
#include "formats/crowd_maxscript.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "formats/json_input.h"
#include "kine/rig/retarget.h"
#include "kine/rig/roles.h"
#include "learn/bake.h"
#include "tools/batch_hash.h"
#include "tools/batch_merge.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {

struct CrowdArgs {
  std::string library, layout = "grid", action;
  std::vector<std::string> outs;
  int count = 0;
  float spacing = 1.5f, max_offset = 1.0f, fps = 30.0f;
  std::uint64_t seed = 1;
  std::string max_memory = "2G";
  bool no_scene = false;
};

// A library character from the user's glTF rig (library.json's "rigs"): its copy in the library.
struct LibraryRig {
  std::string file, sha256;
  int skin = -1;
};

struct LibraryEntry {
  std::string character, action, file;
  int variant = 1;
  std::string sha256;
  std::string label() const { return character + " " + action + " v" + std::to_string(variant); }
};

// A library file's name, checked: inside the library.
std::string insideLibrary(const std::string& where, const std::string& file) {
  if (std::filesystem::path(file).is_absolute() || file.find("..") != std::string::npos) {
    throw formats::InputError(where + ": expected a \"file\" inside the library, found \"" + file + "\"");
  }
  return file;
}

// LIBRARY/library.json's "rigs" (libraries merged before rigs were copied have none): character -> rig.
std::map<std::string, LibraryRig> readLibraryRigs(const std::string& library) {
  const std::string path = library + "/" + kLibraryIndexName;
  const formats::JsonDocument document(path);  // a file that does not parse: file:line:column
  const nlohmann::json& j = document.root().json();
  std::map<std::string, LibraryRig> out;
  if (!j.is_object() || !j.contains("rigs")) return out;
  if (!j["rigs"].is_object()) throw formats::InputError(document.root()["rigs"].where() + ": expected \"rigs\" to be an object {character: rig}, found " + j["rigs"].dump());
  for (auto it = j["rigs"].begin(); it != j["rigs"].end(); ++it) {
    const nlohmann::json& r = it.value();
    const std::string where = document.root()["rigs"][it.key()].where() + ": rigs." + it.key();
    if (!r.is_object() || !r.contains("file") || !r["file"].is_string() || !r.contains("sha256") || !r["sha256"].is_string() ||
        (r.contains("skin") && !r["skin"].is_number_integer())) {
      throw formats::InputError(where + ": expected an object with \"file\" and \"sha256\" (and an integer \"skin\"), found " + r.dump());
    }
    out[it.key()] = {insideLibrary(where, r["file"]), r["sha256"], r.value("skin", -1)};
  }
  return out;
}

// LIBRARY/library.json, checked: every entry's keys typed, its file inside the library.
std::vector<LibraryEntry> readLibrary(const std::string& library, const std::string& onlyAction) {
  const std::string path = library + "/" + kLibraryIndexName;
  const formats::JsonDocument document(path);  // a file that does not parse: file:line:column
  const nlohmann::json& j = document.root().json();
  if (!j.is_object() || j.value("format", "") != "kine-crowd-library") {
    throw formats::InputError(path + ": expected \"format\": \"kine-crowd-library\" (kine batch merge's index), found another file");
  }
  if (j.value("version", 0) != 1) throw formats::InputError(path + ": expected \"version\": 1, found " + j.value("version", nlohmann::json()).dump());
  if (!j.contains("entries") || !j["entries"].is_array()) throw formats::InputError(path + ": expected a list \"entries\", found none");
  std::vector<LibraryEntry> entries;
  for (std::size_t k = 0; k < j["entries"].size(); ++k) {
    const nlohmann::json& e = j["entries"][k];
    const std::string where = document.root()["entries"][k].where() + ": entries[" + std::to_string(k) + "]";
    if (!e.is_object() || !e.contains("character") || !e["character"].is_string() || !e.contains("action") || !e["action"].is_string() ||
        !e.contains("variant") || !e["variant"].is_number_integer() || !e.contains("file") || !e["file"].is_string() || !e.contains("sha256") ||
        !e["sha256"].is_string()) {
      throw formats::InputError(where + ": expected an object with \"character\", \"action\", \"variant\", \"file\" and \"sha256\", found " + e.dump());
    }
    LibraryEntry le{e["character"], e["action"], insideLibrary(where, e["file"]), e["variant"].get<int>(), e["sha256"]};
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

// --max-memory's text: a number of bytes with an optional K, M, G or T (powers of 1024, an
// optional B after it), e.g. 2G, 500M, 1.5G. At least 1M.
std::uint64_t parseMemorySize(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [rest, ec] = std::from_chars(text.data(), end, value);
  std::string unit(rest, end);
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
  const std::string units = "KMGT";
  double scale = 1;
  if (unit.size() == 1 && units.find(static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0])))) != std::string::npos) {
    for (std::size_t k = 0; k <= units.find(static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0])))); ++k) scale *= 1024;
  } else if (!unit.empty()) {
    value = -1;
  }
  const double bytes = value * scale;
  if (ec != std::errc() || rest == text.data() || !std::isfinite(bytes) || bytes < 1048576.0 || bytes > 1125899906842624.0) {
    throw std::invalid_argument("--max-memory: expected a size from 1M to 1024T such as 2G or 500M, got '" + text + "'");
  }
  return static_cast<std::uint64_t>(bytes);
}

// A GLB's header gives its length in 32 bits.
constexpr std::uint64_t kGlbLimitBytes = std::uint64_t{4} << 30;

// Variants of one character share its skeleton (and so, in the files, its mesh) when their
// skeletons are the same joint for joint.
bool sameSkeleton(const Skeleton& a, const Skeleton& b) {
  if (a.jointCount() != b.jointCount()) return false;
  for (int j = 0; j < a.jointCount(); ++j) {
    if (a.name(j) != b.name(j) || a.parent(j) != b.parent(j) || a.restOffset(j) != b.restOffset(j) || a.restRotation(j) != b.restRotation(j)) return false;
    const auto& p = a.box(j);
    const auto& q = b.box(j);
    if (p.has_value() != q.has_value()) return false;
    if (p && (p->center != q->center || p->axes != q->axes || p->half_extents != q->half_extents)) return false;
  }
  return true;
}

// Each variant of a character from the user's glTF rigs retargeted onto its rig (read once, as
// kine retarget reads a target), with its hand on the knob and its feet planted, as
// `kine retarget ACTION --to RIG --contacts` does: the glTF shows the rig, the MAXScript the Biped.
void retargetOntoRigs(const CrowdArgs& args, const std::vector<LibraryEntry>& entries, const std::vector<std::size_t>& order, std::size_t used,
                      const std::map<std::string, LibraryRig>& libraryRigs, const std::vector<formats::LoadedAction>& actions,
                      const std::vector<MotionClip>& clips, const std::vector<learn::BakeReport>& bakeReports,
                      std::map<std::string, std::unique_ptr<formats::CrowdRig>>& rigOf, std::vector<MotionClip>& rigClips,
                      std::vector<std::string>& contactMisses) {
  const CrowdArgs* a = &args;
  for (std::size_t k = 0; k < used; ++k) {
    const LibraryEntry& e = entries[order[k]];
    const auto found = libraryRigs.find(e.character);
    if (found == libraryRigs.end()) continue;
    const std::string rigPath = a->library + "/" + found->second.file;
    auto known = rigOf.find(e.character);
    if (known == rigOf.end()) {
      if (sha256Hex(formats::readText(rigPath)) != found->second.sha256) {
        throw formats::InputError(rigPath + ": expected the bytes library.json records (sha256 " + found->second.sha256 +
                                  "), found others (changed after kine batch merge?)");
      }
      std::unique_ptr<formats::CrowdRig> read;
      if (formats::gltfCharacterHasMesh(rigPath)) {
        RigOptions rigOptions;
        rigOptions.skin = found->second.skin;
        Rig r = loadRig(rigPath, false, rigOptions);
        read = std::make_unique<formats::CrowdRig>();
        read->file = rigPath;
        read->character.skeleton = std::move(r.skeleton);
        read->character.clip = std::move(r.clip);
        read->character.joint_nodes = std::move(r.joint_nodes);
      } else {
        // Bones alone: nothing of the rig to show, so the Biped's boxes stand in for it.
        std::cerr << "kine crowd: " << rigPath << " has no mesh: " << e.character << " is in the glTF as the Biped its jobs learned on\n";
      }
      known = rigOf.emplace(e.character, std::move(read)).first;
    }
    if (!known->second) continue;
    formats::CrowdRig* rig = known->second.get();
    const Skeleton& source = actions[k].task->skeleton();
    const RoleMap sourceRoles = mapRoles(source), rigRoles = mapRoles(rig->character.skeleton);
    try {
      requireBodyRoles(rig->character.skeleton, rigRoles);
    } catch (const std::invalid_argument& error) {
      throw formats::InputError(rigPath + ": the character " + error.what());
    }
    const ContactOptions contacts = knobContacts(actions[k], clips[k], bakeReports[k]);
    RetargetOptions options;
    options.motion_joint = rootMotionJoint(rig->character.skeleton, rigRoles, &rig->character.clip);
    options.contacts = &contacts;
    RetargetReport report;
    rigClips[k] = retargetClip(source, sourceRoles, clips[k], rig->character.skeleton, rigRoles, options, &report);
    for (const ContactResult& c : report.contacts) {
      const float promise = c.foot ? 0.01f : 0.02f;
      if (c.max_error_m <= promise) continue;
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s: its %s misses its contact by %.3f m (promise %.2f m) over frames %d-%d on %s", e.label().c_str(),
                    c.foot ? "foot" : "hand", c.max_error_m, promise, c.first_frame, c.last_frame, found->second.file.c_str());
      contactMisses.push_back(buf);
    }
  }
}

// The glTF outputs (with their .bin), then the MAXScript, streamed one table at a time.
void writeCrowd(const std::vector<std::pair<std::string, std::string>>& outputs, const std::vector<formats::CrowdMember>& crowd, int n) {
  std::vector<formats::FileContents> files;
  std::string maxScriptOut;
  for (const auto& [out, format] : outputs) {
    if (format == "ms") {
      maxScriptOut = out;  // streamed below, one table at a time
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
}

// What the crowd takes, known before it is made: the memory to build it and each file's size,
// all under --max-memory (3ds Max reads a script whole, an engine a GLB), so a crowd too large
// is refused with its figures rather than met by std::bad_alloc halfway through. Returns the
// memory estimate.
std::uint64_t checkCrowdMemory(const std::vector<std::pair<std::string, std::string>>& outputs, const std::vector<formats::CrowdMember>& crowd,
                               bool gltf, bool ms, std::uint64_t maxMemory) {
  const int n = static_cast<int>(crowd.size());
  const auto megabytes = [](std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; };
  const std::uint64_t memory = formats::estimateCrowdMemoryBytes(crowd, gltf, ms);
  std::string sizes;
  std::uint64_t largest = memory;
  bool tooLargeGlb = false;
  for (const auto& [out, format] : outputs) {
    const std::uint64_t estimate = format == "ms" ? formats::estimateCrowdMaxScriptBytes(crowd) : formats::estimateCrowdGltfBytes(crowd);
    sizes += ", " + out + " about " + megabytes(estimate);
    largest = std::max(largest, estimate);
    tooLargeGlb = tooLargeGlb || (format == "glb" && estimate >= kGlbLimitBytes);
  }
  const std::string figures = "an estimated " + megabytes(memory) + " of memory" + sizes + " (" + std::to_string(n) + " characters, " +
                              std::to_string(crowd.size() ? formats::crowdFrameCount(crowd) : 0) + " frames)";
  const std::string smaller = ": fewer characters (-n), a lower --fps or a smaller --max-offset";
  if (largest > maxMemory) {
    throw std::invalid_argument("--max-memory: expected a crowd within " + megabytes(maxMemory) + ", got " + figures + smaller + ", or a larger --max-memory");
  }
  if (tooLargeGlb) throw std::invalid_argument("-o: expected a GLB under 4096 MB (its header's length is 32 bits), got " + figures + smaller + ", or a .gltf");
  return memory;
}

// What was placed where, the files' sizes, and notes.
void printCrowd(const CrowdArgs& args, const std::vector<LibraryEntry>& entries, const std::vector<std::size_t>& order,
                const formats::CrowdLayout& layout, bool scenes, const std::vector<std::pair<std::string, std::string>>& outputs,
                const std::vector<formats::CrowdMember>& crowd, std::uint64_t memory, std::uint64_t maxMemory,
                const std::vector<std::string>& contactMisses, const std::vector<std::string>& collisions) {
  const CrowdArgs* a = &args;
  const int n = a->count;
  const std::size_t used = std::min<std::size_t>(static_cast<std::size_t>(n), order.size());
  const auto megabytes = [](std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; };
  const int frames = formats::crowdFrameCount(crowd);
  std::cout << "kine crowd: " << n << " characters (" << used << " different variants of " << entries.size() << " in " << a->library << "), "
            << a->layout << " " << (layout.column_spacing == layout.row_spacing || a->layout == "line" ? number2(layout.column_spacing)
                                                                                                                : number2(layout.column_spacing) + " x " + number2(layout.row_spacing))
            << " m apart" << (scenes ? ", each with its own door" : "") << ", " << frames << " frames at " << a->fps << " fps ("
            << number2((frames - 1) / static_cast<double>(a->fps)) << " s):";
  for (const auto& [out, format] : outputs) std::cout << " " << out;
  std::cout << "\n";
  for (int k = 0; k < n; ++k) {
    const formats::CrowdMember& m = crowd[k];
    std::cout << "  " << m.root_name << ": " << m.label << " at (" << number2(m.place.x) << ", " << number2(m.place.z) << "), from "
              << number2(m.offset_frames / static_cast<double>(a->fps)) << " s" << (m.rig ? ", in the glTF as " + m.rig->file : "") << "\n";
  }
  // What was written, and per character: a crowd's files grow by a small constant per character.
  std::cout << "kine crowd: sizes:";
  for (const auto& [out, format] : outputs) {
    std::error_code error;
    std::uint64_t bytes = 0;
    for (const std::string& f : filesWritten(out, format)) bytes += std::filesystem::is_regular_file(f, error) ? std::filesystem::file_size(f, error) : 0;
    if (error || bytes == 0) continue;  // a device (/dev/stdout) has no size
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.1f MB (%.1f KB per character)", out.c_str(), bytes / 1048576.0, bytes / 1024.0 / n);
    std::cout << buf;
  }
  std::cout << "; memory estimated " << megabytes(memory) << " of --max-memory " << megabytes(maxMemory) << "\n";
  if (static_cast<std::size_t>(n) > order.size()) {
    std::cerr << "kine crowd: " << n << " characters but " << order.size() << " variants in the library: characters " << order.size() + 1 << " to "
              << n << " repeat the variants of characters 1 to " << n - order.size() << " in turn (each at its own place and offset)\n";
  }
  for (const std::string& miss : contactMisses) std::cerr << "kine crowd: note: " << miss << ", which the shot shows\n";
  // A variant's baked contact with its own scene: kine export of that variant reports it (exit 1).
  for (const std::string& c : collisions) {
    std::cerr << "kine crowd: note: " << c << " in its own scene" << (scenes ? ", which the shot shows" : " (not part of the crowd)") << "\n";
  }
}

// kine crowd: read, bake, place, write, say.
int runCrowd(const CrowdArgs& args) {
  const CrowdArgs* a = &args;
  // Every check and every read before the first byte is written.
  const std::uint64_t maxMemory = parseMemorySize(a->max_memory);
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
  const std::map<std::string, LibraryRig> libraryRigs = readLibraryRigs(a->library);
  std::vector<std::string> inputs = {a->library + "/" + kLibraryIndexName};
  for (const LibraryEntry& e : entries) inputs.push_back(a->library + "/" + e.file);
  for (const auto& [character, rig] : libraryRigs) inputs.push_back(a->library + "/" + rig.file);
  checkOutputsAreNotInputs("-o", written, inputs);

  const std::vector<std::size_t> order = interleaved(entries);
  const int n = a->count;
  const std::size_t used = std::min<std::size_t>(static_cast<std::size_t>(n), order.size());
  // Each entry used is read, checked against the bytes the index recorded, and baked once.
  std::map<std::size_t, std::size_t> loadedOf;
  std::vector<formats::LoadedAction> actions;
  std::vector<MotionClip> clips;
  std::vector<std::string> collisions;
  std::vector<learn::BakeReport> bakeReports;
  actions.reserve(used);
  clips.reserve(used);
  learn::BakeOptions bake;
  bake.fps = a->fps;
  for (std::size_t k = 0; k < used; ++k) {
    const LibraryEntry& e = entries[order[k]];
    const std::string path = a->library + "/" + e.file;
    const std::string bytes = formats::readText(path);
    if (sha256Hex(bytes) != e.sha256) {
      throw formats::InputError(path + ": expected the bytes library.json records (sha256 " + e.sha256 + "), found others (changed after kine batch merge?)");
    }
    actions.push_back(formats::loadAction(path));
    learn::BakeReport& report = bakeReports.emplace_back();
    clips.push_back(learn::bakeRecorded(*actions.back().task, actions.back().file.recorded, bake, &report));
    if (report.first_collision_frame >= 0) collisions.push_back(e.label() + ": collision at frame " + std::to_string(report.first_collision_frame));
    loadedOf[order[k]] = k;
  }

  // Characters from the user's glTF rigs: each read once (as kine retarget reads a target), and
  // each variant of it retargeted onto it with its hand on the knob and its feet planted, as
  // `kine retarget ACTION --to RIG --contacts` does: the glTF shows the rig, the MAXScript the Biped.
  std::map<std::string, std::unique_ptr<formats::CrowdRig>> rigOf;
  std::vector<MotionClip> rigClips(used);
  std::vector<std::string> contactMisses;
  if (gltf) retargetOntoRigs(*a, entries, order, used, libraryRigs, actions, clips, bakeReports, rigOf, rigClips, contactMisses);

  // One skeleton per character: its variants point at its first one (one mesh in the glTF).
  std::vector<const Skeleton*> skeletonOf(actions.size());
  std::map<std::string, const Skeleton*> characterSkeleton;
  for (std::size_t k = 0; k < used; ++k) {
    const Skeleton& own = actions[k].task->skeleton();
    const auto [it, first] = characterSkeleton.emplace(entries[order[k]].character, &own);
    skeletonOf[k] = !first && sameSkeleton(*it->second, own) ? it->second : &own;
  }

  // Variants, scenes, places and offsets. The offsets are whole frames, from the seed alone.
  // With scenes, neighbours stand at least --spacing apart and far enough that their scenes
  // (at every door angle) and their bodies (at every frame) keep apart.
  std::vector<formats::CrowdMember> crowd;
  std::vector<formats::CrowdFootprint> variantFootprint(used);
  for (int k = 0; k < n; ++k) {
    const std::size_t slot = static_cast<std::size_t>(k) % order.size();
    const std::size_t loaded = loadedOf.at(order[slot]);
    formats::CrowdMember m;
    m.skeleton = skeletonOf[loaded];
    m.clip = &clips[loaded];
    m.biped = actions[loaded].file.character;
    m.label = entries[order[slot]].label();
    m.root_name = crowdRootName(m.skeleton->name(0), k + 1);
    const auto rig = rigOf.find(entries[order[slot]].character);
    if (rig != rigOf.end() && rig->second) {
      m.rig = rig->second.get();
      m.rig_clip = &rigClips[loaded];
    }
    const Scene& scene = actions[loaded].task->world().scene();
    if (!a->no_scene && !scene.objects.empty()) m.scene = &scene;
    if (static_cast<std::size_t>(k) < used && m.scene) variantFootprint[loaded] = formats::crowdFootprint(m);
    crowd.push_back(m);
  }
  const bool scenes = std::any_of(crowd.begin(), crowd.end(), [](const formats::CrowdMember& m) { return m.scene != nullptr; });
  std::vector<formats::CrowdFootprint> footprints;
  for (int k = 0; k < n; ++k) {
    if (scenes) footprints.push_back(variantFootprint[loadedOf.at(order[static_cast<std::size_t>(k) % order.size()])]);
    else footprints.push_back({});  // --no-scene: --spacing apart, as given
  }
  const formats::CrowdLayout layout = formats::crowdLayout(footprints, a->layout, a->spacing);
  std::mt19937_64 rng(a->seed);
  const int maxOffset = static_cast<int>(std::lround(a->max_offset * a->fps));
  for (int k = 0; k < n; ++k) {
    crowd[k].place = layout.places[k];
    crowd[k].offset_frames = maxOffset > 0 ? static_cast<int>(rng() % static_cast<std::uint64_t>(maxOffset + 1)) : 0;
  }
  // The timeline starts when the first character does.
  int firstOffset = crowd.front().offset_frames;
  for (const formats::CrowdMember& m : crowd) firstOffset = std::min(firstOffset, m.offset_frames);
  for (formats::CrowdMember& m : crowd) m.offset_frames -= firstOffset;

  const std::uint64_t memory = checkCrowdMemory(outputs, crowd, gltf, ms, maxMemory);
  writeCrowd(outputs, crowd, n);

  printCrowd(*a, entries, order, layout, scenes, outputs, crowd, memory, maxMemory, contactMisses, collisions);
  return kExitOk;
}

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
  cmd->add_flag("--no-scene", a->no_scene,
               "Leave out each character's own wall, door and knob (by default each door character has its scene, placed with it, "
               "its door swinging with its action, and neighbours stand far enough apart that no two scenes overlap)");
  cmd->add_option("--max-memory", a->max_memory,
                  "Refuse (exit 2, nothing written) a crowd whose estimated memory to build, or any of whose files, is larger: "
                  "bytes with K, M, G or T (powers of 1024), e.g. 500M")
      ->capture_default_str();
  return [a]() { return runCrowd(*a); };
}

}  // namespace kine::cli
