// readMesh on hand-written cubes in every format (the binary STL written here, byte by byte,
// as the format's specification lays it out) and on hostile files: each is read or rejected
// with an InputError naming the file, never a crash, a hang or a read outside the file.
#include "formats/mesh_read.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/input_error.h"
#include "kine/mesh/obb_fit.h"

namespace kine::formats {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(__FILE__).parent_path().parent_path() / "data" / "mesh";

fs::path scratchDir() {
  const fs::path dir = fs::temp_directory_path() / ("kine_mesh_read_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// The cube's 12 triangles with each corner written out, as STL stores them.
std::vector<std::array<float, 9>> cubeFacets() {
  const float c[8][3] = {{-.5f, -.5f, -.5f}, {.5f, -.5f, -.5f}, {.5f, .5f, -.5f}, {-.5f, .5f, -.5f},
                         {-.5f, -.5f, .5f},  {.5f, -.5f, .5f},  {.5f, .5f, .5f},  {-.5f, .5f, .5f}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<std::array<float, 9>> out;
  for (const auto& q : quads) {
    for (const auto& t : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      std::array<float, 9> f{};
      for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) f[static_cast<std::size_t>(3 * k + j)] = c[t[static_cast<std::size_t>(k)]][j];
      }
      out.push_back(f);
    }
  }
  return out;
}

void putU32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void putF32(std::string& s, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  putU32(s, v);
}

// 80-byte header, uint32 count, per facet: normal, three corners (float32 LE), uint16 attribute.
// `claimed` lets a test lie about the count.
std::string binaryStl(const std::vector<std::array<float, 9>>& facets, std::uint32_t claimed, std::string header) {
  header.resize(80, ' ');
  std::string s = header;
  putU32(s, claimed);
  for (const auto& f : facets) {
    for (int i = 0; i < 3; ++i) putF32(s, 0.0f);  // readers recompute normals
    for (const float x : f) putF32(s, x);
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}

fs::path writeFile(const std::string& name, const std::string& bytes) {
  const fs::path p = scratchDir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

void expectUnitCube(const TriangleMesh& m, const std::string& name) {
  SCOPED_TRACE(name);
  EXPECT_EQ(m.triangles.size(), 12u);  // six quads, fan-triangulated, or twelve facets
  const std::vector<TriangleMesh> parts = connectedParts(m);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].vertices.size(), 8u);
  EXPECT_NEAR(convexHullVolume(m.vertices), 1.0, 1e-6);
  for (const glm::vec3& v : m.vertices) {
    for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(std::abs(v[i]), 0.5f);
  }
  double area = 0.0;  // the surface is closed and complete: 6 unit faces
  for (const auto& t : m.triangles) {
    area += 0.5 * glm::length(glm::cross(m.vertices[static_cast<std::size_t>(t[1])] - m.vertices[static_cast<std::size_t>(t[0])],
                                         m.vertices[static_cast<std::size_t>(t[2])] - m.vertices[static_cast<std::size_t>(t[0])]));
  }
  EXPECT_NEAR(area, 6.0, 1e-5);
}

TEST(MeshRead, CubeInEveryFormat) {
  for (const char* name : {"cube.obj", "cube.off", "cube_ascii.ply", "cube_ascii.stl"}) {
    expectUnitCube(readMesh((kData / name).string()), name);
  }
}

TEST(MeshRead, BinaryStlCube) {
  const auto facets = cubeFacets();
  expectUnitCube(readMesh(writeFile("cube_binary.stl", binaryStl(facets, 12, "binary cube")).string()), "binary");
  // A binary file whose header starts with "solid", as some exporters write it.
  expectUnitCube(readMesh(writeFile("cube_solid_header.STL", binaryStl(facets, 12, "solid cube exported")).string()),
                 "binary with solid header, upper-case extension");
}

TEST(MeshRead, MaterialLibraryIsNeverOpened) {
  const TriangleMesh m = readMesh((kData / "mtllib_dev_zero.obj").string());  // would never end
  EXPECT_EQ(m.triangles.size(), 1u);
}

std::string messageOf(const std::string& path) {
  try {
    readMesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read without error)";
}

TEST(MeshRead, HostileFixturesAreInputErrorsNamingTheFile) {
  struct Case {
    const char* file;
    const char* expected;  // part of the message
  };
  const Case cases[] = {
      {"hostile_truncated.off", "expected 8 vertices as the header says, found 3"},
      {"hostile_huge_counts.off", "4000000000 elements claimed in"},
      {"hostile_huge_counts.ply", "8000000000 elements claimed in"},
      {"hostile_truncated_binary.ply", "expected"},
      {"hostile_garbage.ply", "expected"},
      {"hostile_nan.obj", ":3:3: expected a finite number, found 'nan'"},
      {"hostile_inf.obj", ":3:3: expected a finite number, found 'inf'"},
      {"hostile_overflow.off", ":4:1: expected a finite number, found '1e999'"},
      {"hostile_no_faces.obj", "at least one face"},
      {"hostile_bad_index.obj", ":4:7: expected a vertex index from 1 to 3 (or -1 to -3), found '99'"},
      {"hostile_truncated_ascii.stl", "expected"},
  };
  for (const Case& c : cases) {
    const std::string path = (kData / c.file).string();
    const std::string message = messageOf(path);
    EXPECT_EQ(message.rfind(path + ":", 0), 0u) << c.file << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.file << ": " << message;
  }
}

// A face corner past the vertices is an error at its line and column, whatever OpenMesh would
// have done with it (bound it to a vertex it added splitting a non-manifold edge, or dropped
// the face). The crate: a unit cube whose faces meet in a non-manifold way, then one bad index.
TEST(MeshRead, FaceIndicesPastTheVerticesAreErrorsAtTheirPlace) {
  const std::string cube = "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
                           "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n";
  const std::string faces = "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 1 2 7\nf 2 1 7\n";
  const struct {
    const char* name;
    std::string text;
    const char* expected;
  } cases[] = {
      {"crate_past.obj", cube + faces + "f 1 2 9\n", ":17:7: expected a vertex index from 1 to 8 (or -1 to -8), found '9'"},
      {"crate_zero.obj", cube + "f 0 1 2\n", ":9:3: expected a vertex index from 1 to 8 (or -1 to -8), found '0'"},
      {"crate_slash.obj", cube + "f 1/1 2/2 12/3\n", ":9:11: expected a vertex index from 1 to 8 (or -1 to -8), found '12/3'"},
      {"crate_negative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n", ":3:9: expected a vertex index from 1 to 3 (or -1 to -2), found '-3'"},
      {"crate_word.obj", cube + "f 1 2 x\n", ":9:7: expected a vertex index from 1 to 8 (or -1 to -8), found 'x'"},
      {"crate_past.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 4\n", ":8:7: expected a vertex index from 0 to 3, found '4'"},
      {"crate_negative.off", "OFF 4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n\n3 0 -1 2\n", ":7:5: expected a vertex index from 0 to 3, found '-1'"},
      {"crate_short.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2\n", ":7:7: expected 4 vertex indices, found '2'"},
      // A vertex OpenMesh would skip (two numbers) renumbers every later one.
      {"crate_short_vertex.obj", "v 0 0 0\nv 1 0 0\nv 1 1\nv 0 1 0\nf 1 2 3\n", ":3:6: expected three coordinates on a vertex line, found 'the line's end'"},
      {"crate_llong_min.obj", cube + "f 1 2 -9223372036854775808\n", ":9:7: expected a vertex index from 1 to 8 (or -1 to -8), found '-9223372036854775808'"},
      {"crate_vertical_tab.obj", cube + "f\v1 3 9\n", ":9:7: expected a vertex index from 1 to 8 (or -1 to -8), found '9'"},
  };
  for (const auto& c : cases) {
    const std::string path = writeFile(c.name, c.text).string();
    const std::string message = messageOf(path);
    EXPECT_EQ(message.rfind(path + ":", 0), 0u) << c.name << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
  }
  // The same files with every index in range read, the crate's size as written.
  const TriangleMesh crate = readMesh(writeFile("crate_good.obj", cube + faces).string());
  for (const glm::vec3& v : crate.vertices) EXPECT_LE(glm::length(v), std::sqrt(0.75f) + 1e-5f);
  // A comment after a face's corners is no corner.
  EXPECT_EQ(readMesh(writeFile("crate_comment.obj", cube + "f 1 2 3 # a triangle\n").string()).triangles.size(), 1u);
  EXPECT_NO_THROW(readMesh(writeFile("crate_good.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n").string()));
}

TEST(MeshRead, BadPathsAndBinaryStlLies) {
  const auto facets = cubeFacets();
  const struct {
    std::string path;
    const char* expected;
  } cases[] = {
      {(kData / "missing.obj").string(), "cannot open"},
      {(kData / "cube.3ds").string(), "ending in .obj, .off, .ply or .stl, found '.3ds'"},
      {(kData / "README").string(), "found no extension"},
      {writeFile("directory.obj", "").parent_path().string() + "/", "found no extension"},
      {writeFile("empty.off", "").string(), "found an empty file"},
      // Claims 1000 facets and holds 12: neither binary nor ASCII.
      {writeFile("lying_count.stl", binaryStl(facets, 1000, "binary")).string(), "binary STL of 84 + 50 n bytes"},
      // Claims 0 and has bytes after: ASCII by size, and not ASCII STL.
      {writeFile("zero_count.stl", binaryStl(facets, 0, "binary")).string(), "neither"},
      {writeFile("empty_binary.stl", binaryStl({}, 0, "binary")).string(), "at least one face"},
  };
  for (const auto& c : cases) {
    const std::string message = messageOf(c.path);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.path << ": " << message;
  }
}

TEST(MeshRead, DirectoriesFifosAndTheSizeCap) {
  const fs::path dir = scratchDir() / "a_directory.obj";
  fs::create_directories(dir);
  EXPECT_NE(messageOf(dir.string()).find("expected a regular file, found a directory"), std::string::npos);
  const fs::path fifo = scratchDir() / "pipe.stl";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(messageOf(fifo.string()).find("expected a regular file, found a FIFO"), std::string::npos);
  ::setenv("KINE_MAX_INPUT_BYTES", "100", 1);
  const std::string capped = messageOf((kData / "cube.obj").string());
  ::unsetenv("KINE_MAX_INPUT_BYTES");
  EXPECT_NE(capped.find("at most 100 bytes"), std::string::npos) << capped;
  fs::remove_all(scratchDir());
}

}  // namespace
}  // namespace kine::formats
