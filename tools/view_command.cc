// `kine view FILE -o DIR/`: a folder that plays FILE in a web browser. FILE is a learned
// action.json (baked and written as GLB, with the learning curve from the curve.csv beside it),
// a .glb, a .gltf (packed into one GLB with its .bin and images) or a .bvh. DIR/index.html is
// self-contained (script, model and curve inline) so that it plays from file:// and from any
// static server; the model file and three.js's LICENSE sit beside it.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "learn/bake.h"
#include "learn/door_task.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/rig_file.h"
#include "tools/view_file.h"
#include "tools/view/glb_pack.h"
#include "tools/view/page.h"
#include "tools/view/view_assets.h"

namespace kine::cli {

namespace {
namespace fs = std::filesystem;


std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string frameSummary(int frames, double fps) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%d frames at %g fps (%.2f s)", frames, fps, frames > 1 ? (frames - 1) / fps : 0.0);
  return buf;
}

// The learned action baked (as kine export does) into an in-memory GLB with its door scene,
// and its learning curve when kine learn's curve.csv lies beside it.
view::PageInput actionPage(const std::string& path, float fps, view::Curve& curve) {
  const formats::LoadedAction a = formats::loadAction(path);
  learn::BakeOptions bake;
  bake.fps = fps;
  learn::BakeReport report;
  const MotionClip clip = learn::bakeRecorded(*a.task, a.file.recorded, bake, &report);
  formats::GltfWriteOptions o;
  o.binary = true;
  o.generator = std::string("kine ") + KINE_VERSION;
  view::PageInput page;
  page.kind = "glb";
  page.model = formats::gltfBytes(a.task->skeleton(), clip, &a.task->world().scene(), "model.glb", o).main;
  page.fps = fps;
  page.touch_frame = report.touch_frame;
  page.door_open_frame = report.door_open_frame;
  page.summary = std::string(learn::controlName(a.file.options.control)) + " control, seed " + std::to_string(a.file.learning.seed) + ", " +
                 std::to_string(a.file.recorded.actions.size()) + " actions" + (a.file.solved ? "" : " (not solved)") + "; " +
                 frameSummary(report.frames, fps);
  if (report.touch_frame >= 0) {
    page.summary += (a.task->kind() == learn::TaskKind::kGrab ? "; closes the hand on the " + a.file.options.object + " at frame "
                                                              : std::string("; touches the knob at frame ")) +
                    std::to_string(report.touch_frame);
  }
  const std::string curvePath = (fs::path(path).parent_path() / "curve.csv").string();
  std::error_code ec;
  const fs::file_status curveStatus = fs::symlink_status(curvePath, ec);
  if (!ec && fs::is_symlink(curveStatus)) {
    // The rule of a .gltf's files: no other file's bytes reach the page through a link.
    std::cerr << "kine view: " << curvePath << ": expected the curve.csv kine learn wrote, found a symbolic link; the page shows no learning curve\n";
  } else if (!ec && fs::exists(curveStatus)) {
    try {
      curve = view::parseCurveCsv(formats::readText(curvePath));
      page.curve = &curve;
    } catch (const std::exception& e) {
      std::cerr << "kine view: " << curvePath << ": " << e.what() << "; the page shows no learning curve\n";
    }
  }
  return page;
}

view::PageInput rigPage(const std::string& path, const std::string& ext, const RigOptions& rigOptions, const std::string& animation) {
  // kine's own reader first: a clear "file: expected X, found Y" for a malformed file, and every
  // index checked before the browser sees it.
  RigOptions options = rigOptions;
  options.gltf_units = true;  // a converter's centimetres taken as such (said), as learn and retarget take them
  const Rig rig = loadRig(path, false, options);
  printNotes(path, rig);
  view::PageInput page;
  if (ext == ".bvh") {
    page.kind = "bvh";
    page.model = formats::readText(path);
    page.metres_per_unit = rig.metres_per_unit;
    page.fps = rig.bvh && rig.bvh->frame_time > 0 ? 1.0 / rig.bvh->frame_time : 0.0;
    page.summary = "BVH, " + std::to_string(rig.skeleton.jointCount()) + " joints; " + frameSummary(rig.bvh ? rig.bvh->frames : 0, page.fps);
    return page;
  }
  page.kind = "glb";
  page.metres_per_unit = rig.metres_per_unit;  // the page draws the file scaled to metres
  if (ext == ".glb") {
    page.model = formats::readText(path);
    if (!view::looksLikeGlb(page.model)) throw formats::InputError(path + ": expected a GLB (glTF 2.0 binary), found another file");
  } else {
    page.model = view::packGltfAsGlb(path);
  }
  const std::vector<formats::GltfAnimationInfo> animations = formats::listGltfAnimations(path);
  if (!animation.empty()) {
    std::string names;
    bool found = false;
    for (const formats::GltfAnimationInfo& info : animations) {
      found = found || info.name == animation;
      names += (names.empty() ? "'" : ", '") + info.name + "'";
    }
    if (!found) {
      throw formats::InputError(path + ": expected an animation named '" + animation + "' (--animation), found " +
                                (names.empty() ? std::string("none") : names));
    }
    page.animation = animation;
  }
  page.summary = "glTF, " + std::to_string(rig.skeleton.jointCount()) + " joints; " + std::to_string(animations.size()) +
                 (animations.size() == 1 ? " animation" : " animations");
  for (std::size_t i = 0; i < animations.size() && i < 4; ++i) page.summary += (i == 0 ? ": " : ", ") + animations[i].name;
  if (animations.size() > 4) page.summary += ", ...";
  return page;
}
}  // namespace

std::string writeViewFolder(const ViewRequest& request) {
  const std::string ext = lowerExtension(request.input);
  const bool isAction = ext == ".json";
  if (!isAction && ext != ".glb" && ext != ".gltf" && ext != ".bvh") {
    throw std::invalid_argument("FILE: expected an action.json, .glb, .gltf or .bvh, got '" + request.input + "'");
  }
  if (isAction && !request.rig.units.empty()) throw std::invalid_argument("--units: expected a .bvh, .glb or .gltf with it, got '" + request.input + "'");
  if (!isAction && request.fps > 0) throw std::invalid_argument("--fps: expected an action.json with it, got '" + request.input + "'");
  if (!request.animation.empty() && ext != ".glb" && ext != ".gltf") {
    throw std::invalid_argument("--animation: expected a .glb or .gltf with it (its animations by name), got '" + request.input + "'");
  }
  std::error_code ec;
  const fs::path dir(request.out);
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw std::invalid_argument("-o: expected a folder, got the file '" + request.out + "'");
  }
  const std::string modelName = ext == ".bvh" ? "model.bvh" : "model.glb";
  const std::string html = (dir / "index.html").string(), model = (dir / modelName).string(),
                    license = (dir / "LICENSE.three.txt").string();
  const std::string stem = request.input.substr(0, request.input.size() - ext.size());
  const std::string curve = (fs::path(request.input).parent_path() / "curve.csv").string();
  checkOutputsAreNotInputs("-o", {html, model, license}, {request.input, ext == ".gltf" ? stem + ".bin" : "", isAction ? curve : ""});

  view::Curve curveData;
  const float fps = request.fps > 0 ? request.fps : 30.0f;
  view::PageInput page = isAction ? actionPage(request.input, fps, curveData) : rigPage(request.input, ext, request.rig, request.animation);
  page.title = fs::path(request.input).filename().string();
  page.model_file = modelName;
  page.generator = std::string("kine ") + KINE_VERSION;
  const std::string text = view::indexHtml(page);

  const bool made = !fs::exists(dir, ec);
  if (made && !fs::create_directories(dir, ec) && ec) {
    throw OutputError("cannot make the folder " + request.out + ": " + ec.message());
  }
  try {
    formats::writeFilesAtomically({{html, text}, {model, page.model}, {license, std::string(view::threeLicense())}});
  } catch (...) {
    if (made) fs::remove(dir, ec);  // only if still empty: nothing was written
    throw;
  }
  return html + " (" + page.summary + "; " + modelName + " and LICENSE.three.txt beside it)";
}

Runner addViewCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write a folder whose index.html plays FILE in a web browser, opened from disk or from any static server");
  cmd->footer(
      "FILE is a learned action.json (baked as for kine export --format glb, the door scene included; the touch of the knob "
      "is marked on the timeline and kine learn's curve.csv beside it is plotted), a .glb, a .gltf (packed into one GLB with "
      "its .bin and images) or a .bvh (the skeleton drawn). The page has play/pause, a timeline with frame and time, speed, "
      "the file's animations, orbiting (drag; wheel to zoom) and a toggle for kine's collision boxes. Nothing is fetched from "
      "the network when it plays. The folder DIR (-o) is made if missing; DIR/index.html, DIR/model.glb or DIR/model.bvh and "
      "DIR/LICENSE.three.txt are replaced whole or not at all.");
  auto a = std::make_shared<ViewRequest>();
  cmd->add_option("file", a->input, "action.json (from kine learn), .glb, .gltf or .bvh")->required();
  cmd->add_option("-o,--out", a->out, "Output folder (made if missing)")->required();
  cmd->add_option("--fps", a->fps, "For an action.json: frames per second of the bake, 1 to 1000 (default 30)")
      ->check(numberIn(1, 1000, true, true, "frames per second"));
  cmd->add_option("--animation", a->animation, "For a .glb or .gltf: the animation the page opens on, by name (default: the last, "
                                               "the one kine retarget or export added)");
  cmd->add_option("--units", a->rig.units,
                  "For a .bvh, .glb or .gltf: its units, m, cm, mm, in or metres per unit (default: a BVH's guessed from a human height, a "
                  "glTF's metres unless it is no human height in metres and a converter's centimetres make it one; said)");
  return [a]() {
    const std::string wrote = writeViewFolder(*a);  // first: nothing is printed when it throws
    std::cout << "kine view: wrote " << wrote << "; open it in a browser, from disk or served\n";
    return kExitOk;
  };
}

}  // namespace kine::cli
