// kine convert over a folder of 1,000 small BVH files (written in the setup into a temporary
// folder): files per second end to end, through the binary with its thread pool.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

namespace {

namespace fs = std::filesystem;

// A 5-joint leg-and-spine rig, 60 frames at 30 fps, centimetres: the shape of a small mocap clip.
std::string smallBvh(int k) {
  std::string s =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT LeftUpLeg\n\t{\n\t\tOFFSET 9 -4 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT LeftLeg\n\t\t{\n\t\t\tOFFSET 0 -43 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 -42 0\n\t\t\t}\n\t\t}\n\t}\n"
      "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT Head\n\t\t{\n\t\t\tOFFSET 0 60 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 20 0\n\t\t\t}\n\t\t}\n\t}\n}\nMOTION\nFrames: 60\nFrame Time: 0.0333333\n";
  for (int f = 0; f < 60; ++f) {
    s += "0 95 " + std::to_string(f * 2) + " 0 0 0";
    for (int j = 0; j < 4; ++j) s += " " + std::to_string((f + k + j) % 40) + " 0 0";
    s += "\n";
  }
  return s;
}

void ConvertFolderOf1000Bvh(benchmark::State& state, const char* format) {
  const fs::path dir = fs::temp_directory_path() / ("kine_convert_bench_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "in");
  for (int k = 0; k < 1000; ++k) std::ofstream(dir / "in" / ("clip" + std::to_string(k) + ".bvh")) << smallBvh(k);
  const std::string command = std::string(KINE_BINARY) + " convert " + (dir / "in").string() + " -o " + (dir / "out").string() +
                              "/ --format " + format + " --units cm > /dev/null";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) state.SkipWithError("kine convert failed");
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  fs::remove_all(dir);
}

BENCHMARK_CAPTURE(ConvertFolderOf1000Bvh, to_glb, "glb")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(ConvertFolderOf1000Bvh, to_bvh, "bvh")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
