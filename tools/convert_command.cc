// `kine convert IN -o OUT [--format bvh|gltf|glb|ms|fbx]`: any motion kine reads (a BVH, a glTF
// or GLB skin and animation, a learned action.json) written in any of our formats, with the
// everyday edits on the way (kine/clip_edit: --rest-from, --from/--to, --fps, --in-place,
// --mirror, --names, --out-units, --up). IN may also be a folder or a glob and OUT a folder:
// each file is converted on its own thread pool slot; a bad file is reported and skipped (exit 1).
#include <glob.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/bvh.h"
#include "formats/fbx.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "formats/maxscript.h"
#include "kine/rig/clip_edit.h"
#include "kine/rig/retarget.h"
#include "kine/rig/roles.h"
#include "learn/bake.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/progress_line.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kConvertFormats = {"bvh", "gltf", "glb", "ms", "fbx"};

struct ConvertArgs {
  std::string in, out, format, from, to, rest_from, names = "keep", out_units = "cm", order = "ZXY";
  std::string up;  // "y", "z" or "" (the format's own: y for BVH and glTF, z for MAXScript)
  RigOptions rig;
  double fps = 0.0;  // 0: the source's rate
  bool in_place = false, mirror = false;
  bool force = false;  // a folder convert: redo outputs newer than their inputs too
};

std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// What kine convert reads, told by the extension: "bvh", "gltf" (also .glb), "action".
std::string inputKind(const std::string& path) {
  const std::string e = lowerExtension(path);
  if (e == ".bvh") return "bvh";
  if (e == ".gltf" || e == ".glb") return "gltf";
  if (e == ".json") return "action";
  throw formats::InputError(path + ": not a file kine convert reads (expected a .bvh, .gltf, .glb or action.json" +
                            (e == ".fbx" ? std::string("; FBX is written, not read") : std::string()) + ")");
}

// A time option: seconds ("1.5") or a frame of the source ("f45").
double parseTime(const std::string& option, const std::string& value, double frameTime) {
  const bool frame = !value.empty() && (value[0] == 'f' || value[0] == 'F');
  const std::string number = frame ? value.substr(1) : value;
  double v = 0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
  const bool whole = frame ? number.find_first_not_of("0123456789") == std::string::npos : true;
  if (number.empty() || ec != std::errc() || end != number.data() + number.size() || !std::isfinite(v) || v < 0 || !whole) {
    throw std::invalid_argument(option + ": expected seconds (1.5) or a frame (f45), >= 0, got '" + value + "'");
  }
  return frame ? v * frameTime : v;
}

// The output's up axis for `format`, checked: "y" or "z". glTF is +Y up by its specification;
// MAXScript is 3ds Max's Z-up world, which its writer converts to.
std::string resolvedUp(const std::string& up, const std::string& format) {
  if (!up.empty() && up != "y" && up != "z") throw std::invalid_argument("--up: expected y or z, got '" + up + "'");
  if ((format == "gltf" || format == "glb") && up == "z") {
    throw std::invalid_argument("--up: expected y for glTF output (glTF is always +Y up, by its specification), got z");
  }
  if (format == "fbx" && up == "z") {
    throw std::invalid_argument("--up: expected y for FBX output (the file says +Y up, which Blender, Maya and Unity turn to their own), got z");
  }
  if (format == "ms") {
    if (up == "y") {
      throw std::invalid_argument("--up: expected z for MAXScript output (3ds Max's world is Z-up: the writer always turns kine's +Y up into Max's +Z), got y");
    }
    return "z";
  }
  return up.empty() ? "y" : up;
}

struct Source {
  Skeleton skeleton;
  MotionClip clip;
  std::shared_ptr<formats::LoadedAction> action;  // for an action.json
  std::vector<std::string> notes;
};

Source loadSource(const std::string& path, const ConvertArgs& a) {
  const std::string kind = inputKind(path);
  if (kind == "action") {
    auto action = std::make_shared<formats::LoadedAction>(formats::loadAction(path));
    learn::BakeOptions bake;
    bake.fps = a.fps > 0 ? static_cast<float>(a.fps) : 30.0f;
    MotionClip clip = learn::bakeRecorded(*action->task, action->file.recorded, bake, nullptr);
    return {action->task->skeleton(), std::move(clip), action, {}};
  }
  RigOptions rigOptions = a.rig;
  rigOptions.gltf_units = true;  // a converter's centimetres taken as such, as learn and retarget take them
  Rig rig = loadRig(path, false, rigOptions);
  return {std::move(rig.skeleton), std::move(rig.clip), nullptr, std::move(rig.notes)};
}

// Converts one file; returns the summary. Notes (guesses) go to `notes`.
std::string convertOne(const std::string& in, const std::string& out, const std::string& format, const ConvertArgs& a,
                       std::vector<std::string>& notes) {
  Source src = loadSource(in, a);
  notes.insert(notes.end(), src.notes.begin(), src.notes.end());
  Skeleton skeleton = std::move(src.skeleton);
  MotionClip clip = std::move(src.clip);
  bool moved = false;  // the motion left the action's scene (mirrored, in place)

  if (!a.rest_from.empty()) {
    if (src.action) {
      throw std::invalid_argument("--rest-from: expected a BVH or glTF input (a learned action's rest is its Biped's T-pose), got '" + in + "'");
    }
    Motion rested = restFromTime(skeleton, clip, parseTime("--rest-from", a.rest_from, clip.frameTime()));
    skeleton = std::move(rested.skeleton);
    clip = std::move(rested.clip);
  }

  if (!a.from.empty() || !a.to.empty()) {
    const double duration = clip.duration();
    const double from = a.from.empty() ? 0.0 : parseTime("--from", a.from, clip.frameTime());
    const double to = a.to.empty() ? duration : parseTime("--to", a.to, clip.frameTime());
    clip = trimClip(skeleton, clip, from, to);
  }
  if (a.fps > 0 && !src.action) clip = resampleClip(skeleton, clip, a.fps);
  RoleMap roles = mapRoles(skeleton);
  if (a.in_place) {
    clip = removeRootMotion(skeleton, clip, rootMotionJoint(skeleton, roles, &clip));
    moved = true;
  }
  if (a.mirror) {
    clip = mirrorClip(skeleton, roles, clip);
    moved = true;
  }
  const NameProfile names = parseNameProfile(a.names);
  if (names == NameProfile::kCharacterStudio) requireBodyRoles(skeleton, roles);
  // An action whose scene file places its start in the room: written in the room's frame.
  if (src.action) clip = inRoom(*src.action, clip);
  const Scene room = src.action ? roomScene(*src.action) : Scene{};
  if (format == "bvh" && resolvedUp(a.up, format) == "z") {
    // Last: the edits above take +Y as up (the ground plane, the sagittal plane).
    Motion turned = turnWorld(skeleton, clip, yUpToZUp());
    skeleton = std::move(turned.skeleton);
    clip = std::move(turned.clip);
  }
  const Scene* scene = src.action && !moved ? &room : nullptr;

  if (format == "bvh") {
    formats::BvhWriteOptions o;
    o.rotation_order = a.order;
    o.units = formats::BvhUnits::kCentimetres;
    if (a.out_units == "m") {
      o.units = formats::BvhUnits::kMetres;
    } else if (a.out_units != "cm") {
      Motion scaled = scaleMotion(skeleton, clip, 1.0 / formats::parseRigUnits(a.out_units, "--out-units"));
      skeleton = std::move(scaled.skeleton);
      clip = std::move(scaled.clip);
      o.units = formats::BvhUnits::kMetres;
    }
    if (names == NameProfile::kCharacterStudio) {
      // Character Studio's writer maps Biped names to its words and wants Hips below a root.
      skeleton = renameByRole(skeleton, roles, NameProfile::kBiped);
      if (roles.role_of_joint[0]) {
        Motion grown = addRootAbove(skeleton, clip, "Bip01");
        skeleton = std::move(grown.skeleton);
        clip = std::move(grown.clip);
      }
      o.names = formats::BvhNames::kCharacterStudio;
    } else {
      // Leaves become End Sites in a BVH: a named end below each keeps the leaf a joint.
      Motion ended = addEndSites(renameByRole(skeleton, roles, names), clip);
      skeleton = std::move(ended.skeleton);
      clip = std::move(ended.clip);
    }
    formats::writeFileAtomically(out, [&](std::ostream& stream) { formats::writeBvh(stream, skeleton, clip, o); });
  } else if (format == "gltf" || format == "glb") {
    if (a.out_units != "cm") throw std::invalid_argument("--out-units: expected BVH output (glTF is in metres), got " + format);
    formats::GltfWriteOptions o;
    o.binary = format == "glb";
    o.generator = std::string("kine ") + KINE_VERSION;
    const Skeleton named = withBoneBoxes(renameByRole(skeleton, roles, names));
    formats::writeGltf(named, clip, scene, out, o);
  } else if (format == "ms") {
    if (a.out_units != "cm") throw std::invalid_argument("--out-units: expected BVH output (MAXScript is in centimetres), got " + format);
    formats::MaxScriptOptions o;
    const Skeleton named = renameByRole(skeleton, roles, names);
    // A learned action keeps its Biped (biped.createNew); any other rig becomes named nodes.
    const bool biped = src.action && names != NameProfile::kCharacterStudio;
    o.mode = biped ? formats::MaxScriptMode::kBiped : formats::MaxScriptMode::kNodes;
    if (src.action) o.biped = src.action->file.character;
    o.title = "kine convert " + fs::path(in).filename().string();
    formats::writeFileAtomically(out, formats::writeMaxScript(named, clip, biped ? scene : nullptr, o));
  } else if (format == "fbx") {
    if (a.out_units != "cm") throw std::invalid_argument("--out-units: expected BVH output (FBX is in centimetres), got " + format);
    formats::writeFbx(withBoneBoxes(renameByRole(skeleton, roles, names)), clip, out);
  } else {
    throw std::invalid_argument("--format: expected bvh, gltf, glb, ms or fbx, got '" + format + "'");
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d joints, %d frames at %g fps (%.3f s)", skeleton.jointCount(), clip.frameCount(),
                1.0 / clip.frameTime(), clip.duration());
  return buf;
}

bool hasGlob(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

// Every entry a folder or glob names, links and other files included: none may be written over.
std::vector<std::string> everythingNamed(const std::string& in) {
  std::vector<std::string> all;
  std::error_code ec;
  if (fs::is_directory(in, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(in, ec)) all.push_back(e.path().string());
  } else {
    glob_t g{};
    if (::glob(in.c_str(), 0, nullptr, &g) == 0) {
      for (std::size_t k = 0; k < g.gl_pathc; ++k) all.emplace_back(g.gl_pathv[k]);
    }
    globfree(&g);
  }
  return all;
}

// The files a folder or glob names: those kine convert reads, sorted.
std::vector<std::string> batchInputs(const std::string& in) {
  std::vector<std::string> files;
  auto readable = [](const std::string& p) {
    const std::string e = lowerExtension(p);
    return e == ".bvh" || e == ".gltf" || e == ".glb" || e == ".json";
  };
  std::error_code ec;
  // Regular files only, links not followed: a link in a folder of mocap may point anywhere
  // (~/.ssh/...), and a reader's error quotes the bytes it found. A file meant is named itself.
  const auto regular = [&](const std::string& p) { return fs::is_regular_file(fs::symlink_status(p, ec)); };
  if (fs::is_directory(in, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(in, ec)) {
      if (regular(e.path().string()) && readable(e.path().string())) files.push_back(e.path().string());
    }
  } else {
    glob_t g{};
    if (::glob(in.c_str(), 0, nullptr, &g) == 0) {
      for (std::size_t k = 0; k < g.gl_pathc; ++k) {
        if (regular(g.gl_pathv[k]) && readable(g.gl_pathv[k])) files.emplace_back(g.gl_pathv[k]);
      }
    }
    globfree(&g);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument(in + ": expected .bvh, .gltf, .glb or .json files, found none");
  return files;
}

// Per input, whether its every output file is newer than it (a rerun keeps those); false for
// an input already refused (`errors`) or whose times cannot be read.
std::vector<bool> upToDateOutputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                                  const std::vector<std::string>& errors, const std::string& format) {
  std::vector<bool> upToDate(inputs.size(), false);
  std::error_code ec;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (!errors[k].empty()) continue;
    const fs::file_time_type input = fs::last_write_time(inputs[k], ec);
    if (ec) continue;
    bool newer = true;
    for (const std::string& f : filesWritten(outputs[k], format)) {
      const fs::file_time_type output = fs::last_write_time(f, ec);
      newer = newer && !ec && output > input;
    }
    upToDate[k] = newer;
  }
  return upToDate;
}

// Guesses: each different one once, with how many files it was made for.
void printNotes(const std::vector<std::string>& inputs, const std::vector<std::vector<std::string>>& notes) {
  std::map<std::string, std::pair<std::string, int>> noteFirst;
  std::vector<std::string> noteOrder;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    for (const std::string& n : notes[k]) {
      auto [it, fresh] = noteFirst.emplace(n, std::make_pair(inputs[k], 0));
      if (fresh) noteOrder.push_back(n);
      ++it->second.second;
    }
  }
  for (const std::string& n : noteOrder) {
    const auto& [first, count] = noteFirst[n];
    std::cerr << first << ": " << n << (count > 1 ? " (and " + std::to_string(count - 1) + " more files alike)" : "") << "\n";
  }
}

int convertMany(const ConvertArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  if (a.format.empty()) throw std::invalid_argument("--format: expected bvh, gltf, glb, ms or fbx for a folder of outputs, got none");
  if (std::find(kConvertFormats.begin(), kConvertFormats.end(), a.format) == kConvertFormats.end()) {
    throw std::invalid_argument("--format: expected bvh, gltf, glb, ms or fbx, got '" + a.format + "'");
  }
  resolvedUp(a.up, a.format);
  const std::vector<std::string> inputs = batchInputs(a.in);
  std::error_code ec;
  if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec)) {
    throw std::invalid_argument("-o: expected a folder for several inputs, got the file '" + a.out + "'");
  }
  fs::create_directories(a.out, ec);
  if (ec) throw OutputError("cannot make the folder " + a.out + ": " + ec.message());

  // One output per input; two inputs with one stem would write one file twice.
  std::vector<std::string> outputs(inputs.size());
  std::map<std::string, std::size_t> firstWithName;
  std::vector<std::string> errors(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    outputs[k] = (fs::path(a.out) / (fs::path(inputs[k]).stem().string() + "." + a.format)).string();
    const auto [it, fresh] = firstWithName.emplace(outputs[k], k);
    if (!fresh) errors[k] = inputs[k] + ": skipped: its output " + outputs[k] + " is also " + inputs[it->second] + "'s";
  }
  // No output may be any input (a.bvh's a.glb beside the input a.glb): checked against every
  // input before anything runs, so a refused command has changed nothing.
  std::vector<std::string> written;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (!errors[k].empty()) continue;
    for (std::string& f : filesWritten(outputs[k], a.format)) written.push_back(std::move(f));
  }
  // The inputs, and everything else the folder holds (a link to a file elsewhere, a .gltf's
  // .bin): an output over any of them is refused, whatever the writer would follow.
  std::vector<std::string> guarded = inputs;
  for (std::string& e : everythingNamed(a.in)) guarded.push_back(std::move(e));
  checkOutputsAreNotInputs("-o", written, guarded);
  for (const std::string& w : written) {
    if (fs::is_symlink(fs::symlink_status(w, ec))) {
      throw std::invalid_argument("-o: expected outputs that are not symbolic links in a folder convert, got '" + w + "'");
    }
  }

  // A rerun (after Ctrl-C, or with files added) redoes only what is out of date, as make
  // does: an output whose every file is newer than its input is kept, unless --force.
  const std::vector<bool> upToDate = a.force ? std::vector<bool>(inputs.size(), false) : upToDateOutputs(inputs, outputs, errors, a.format);
  const std::size_t skipped = static_cast<std::size_t>(std::count(upToDate.begin(), upToDate.end(), true));

  std::vector<std::vector<std::string>> notes(inputs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progressMutex;
  ProgressLine progress;
  auto work = [&]() {
    for (std::size_t k = next++; k < inputs.size(); k = next++) {
      if (upToDate[k]) continue;
      if (errors[k].empty()) {
        try {
          convertOne(inputs[k], outputs[k], a.format, a, notes[k]);
        } catch (const std::exception& e) {
          const std::string what = e.what();
          errors[k] = what.rfind(inputs[k], 0) == 0 ? what : inputs[k] + ": " + what;
        }
      }
      const std::size_t n = ++done;
      if (progress.enabled()) {
        ProgressState s;
        s.label = "kine convert";
        s.unit = "files";
        s.done = static_cast<long long>(n);
        s.total = static_cast<long long>(inputs.size() - skipped);
        s.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::lock_guard<std::mutex> lock(progressMutex);
        progress.show(s);
      }
    }
  };
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::min<std::size_t>(cores, inputs.size());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  progress.clear();

  printNotes(inputs, notes);
  std::size_t failed = 0;
  for (const std::string& e : errors) {
    if (e.empty()) continue;
    ++failed;
    std::cerr << "kine convert: " << e << "\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t wrote = inputs.size() - failed - skipped;
  char buf[200];
  std::snprintf(buf, sizeof buf, "kine convert: wrote %zu of %zu files to %s in %.2f s (%.0f files/s, %zu threads)%s\n", wrote,
                inputs.size(), a.out.c_str(), seconds, seconds > 0 ? wrote / seconds : 0.0, threads,
                failed ? (", " + std::to_string(failed) + " failed").c_str() : "");
  std::cout << buf;
  if (skipped > 0) {
    std::cout << "kine convert: skipped " << skipped << " up to date (each output newer than its input; --force redoes them)\n";
  }
  return failed ? kExitFailed : kExitOk;
}

}  // namespace

Runner addConvertCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("convert", "Convert a BVH, glTF/GLB or action.json to BVH, glTF, GLB, MAXScript or FBX, with edits");
  auto a = std::make_shared<ConvertArgs>();
  cmd->add_option("input", a->in, "A .bvh, .gltf, .glb or action.json; or a folder or a quoted glob ('mocap/*.bvh') of them")->required();
  cmd->add_option("-o,--out", a->out, "Output file; for a folder or glob input, a folder (made if missing)")->required();
  cmd->add_option("--format", a->format, "bvh, gltf, glb, ms or fbx; default: the output's extension (required for a folder)");
  addRigOptions(*cmd, a->rig, "", "the input");
  cmd->add_option("--animation", a->rig.animation, "glTF: the animation to read, by name or index (default: the first)");
  cmd->add_option("--fps", a->fps, "Resample to this many frames per second, 1 to 1000 (default: the source's)")
      ->check(numberIn(1, 1000, true, true, "frames per second"));
  cmd->add_option("--from", a->from, "Start of the part kept: seconds (1.5) or a source frame (f45); the output starts at time 0");
  cmd->add_option("--to", a->to, "End of the part kept (included): seconds or a source frame (f90)");
  cmd->add_flag("--in-place", a->in_place, "Remove the root motion on the ground plane (the hips keep their height)");
  cmd->add_flag("--mirror", a->mirror, "Swap left and right (by role) and mirror the motion across the character's sagittal plane");
  cmd->add_option("--names", a->names,
                  "Joint names: keep, biped (Bip01 L UpperArm), cs (Character Studio: Hips, LeftHip, ...) or mixamo (mixamorig:LeftArm)")
      ->capture_default_str();
  cmd->add_option("--out-units", a->out_units, "BVH output units: cm, m, mm, in or metres per unit")->capture_default_str();
  cmd->add_option("--up", a->up, "The output's up axis, y or z (BVH: default y; glTF and FBX: always y; MAXScript: always z, Max's world)");
  cmd->add_option("--rest-from", a->rest_from,
                  "Make the pose at this time the rest pose: seconds (1.5) or a source frame (f0); world motion unchanged");
  cmd->add_option("--rotation-order", a->order, "BVH rotation channel order: ZXY, XYZ, ...")->capture_default_str();
  cmd->add_flag("--force", a->force, "A folder or glob: convert every file, also those whose output is newer than the input (skipped otherwise)");
  return [a]() {
    parseNameProfile(a->names);
    if (!a->up.empty()) resolvedUp(a->up, "bvh");
    if (!a->rest_from.empty()) parseTime("--rest-from", a->rest_from, 1.0);
    if (a->out_units != "cm" && a->out_units != "m") formats::parseRigUnits(a->out_units, "--out-units");
    // Seconds on both sides can be compared before anything is read.
    if (!a->from.empty() && !a->to.empty() && a->from[0] != 'f' && a->to[0] != 'f') {
      const double from = parseTime("--from", a->from, 1.0), to = parseTime("--to", a->to, 1.0);
      if (from > to) throw std::invalid_argument("--from: expected a time before --to (" + a->to + " s), got " + a->from + " s");
    }
    std::error_code ec;
    const bool many = fs::is_directory(a->in, ec) || (hasGlob(a->in) && !fs::exists(a->in, ec));
    if (many) return convertMany(*a);
    inputKind(a->in);
    const std::string format = checkOutputFormat("-o", a->out, a->format, kConvertFormats);
    resolvedUp(a->up, format);
    checkOutputsAreNotInputs("-o", filesWritten(a->out, format), {a->in});
    std::vector<std::string> notes;
    const std::string summary = convertOne(a->in, a->out, format, *a, notes);
    for (const std::string& n : notes) std::cerr << a->in << ": " << n << "\n";
    std::cout << "kine convert: wrote " << a->out << ": " << summary << "\n";
    return kExitOk;
  };
}

}  // namespace kine::cli
