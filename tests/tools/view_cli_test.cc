// kine view of a .gltf whose files are hostile: every external file it names, buffer or image,
// is a regular file inside the glTF's folder reached through no symbolic link, and an image is
// a PNG or JPEG that decodes; anything else is exit 2 with nothing written, and no byte of
// another file reaches the page or the message. The images here are written by stb_image_write
// (an independent encoder), the glTF is the committed textured character with its image moved
// out of its data URI into a file.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>

#include "tests/tools/cli_run.h"

namespace {

namespace fs = std::filesystem;
using kine_test::runKine;
using kine_test::slurpFile;

const std::string kCharacter = std::string(KINE_TEST_DATA) + "/character/";
// Bytes that must never appear in a page or a message: the "other file" of every case.
const std::string kSecret = "KINE-SECRET-7f3a9c-do-not-leak";

std::string work(const std::string& name) {
  const std::string d = testing::TempDir() + "kine_view_cli_" + std::to_string(::getpid()) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

void appendTo(void* context, void* data, int size) { static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size)); }

// A small image in the format asked for, by stb_image_write.
std::string image(const char* format) {
  std::vector<unsigned char> rgb(8 * 8 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<unsigned char>(i * 7);
  std::string bytes;
  if (std::string(format) == "png") stbi_write_png_to_func(appendTo, &bytes, 8, 8, 3, rgb.data(), 8 * 3);
  else stbi_write_jpg_to_func(appendTo, &bytes, 8, 8, 3, rgb.data(), 90);
  return bytes;
}

// The textured character in `dir` with its .bin beside it and its image's URI set to `uri`.
std::string characterWithImage(const std::string& dir, const std::string& uri) {
  nlohmann::json gltf = nlohmann::json::parse(slurpFile(kCharacter + "textured_character.gltf"));
  gltf["images"][0]["uri"] = uri;
  gltf["images"][0].erase("mimeType");
  fs::copy_file(kCharacter + "textured_character.bin", dir + "/textured_character.bin", fs::copy_options::overwrite_existing);
  const std::string path = dir + "/character.gltf";
  writeText(path, gltf.dump());
  return path;
}

// The JSON chunk of a GLB.
nlohmann::json glbJson(const std::string& glb) {
  const auto u32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(glb[at])) | static_cast<std::uint32_t>(static_cast<unsigned char>(glb[at + 1])) << 8 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(glb[at + 2])) << 16 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(glb[at + 3])) << 24;
  };
  return nlohmann::json::parse(glb.substr(20, u32(12)));
}

// The error: the last line on stderr (notes on the rig, such as the skin taken, come before it).
std::string errorLine(const std::string& err) {
  std::string e = err;
  while (!e.empty() && e.back() == '\n') e.pop_back();
  return e.substr(e.rfind('\n') == std::string::npos ? 0 : e.rfind('\n') + 1);
}

struct Refused {
  const char* name;
  const char* expected;  // in the message
};

// The page's model is packed from the .gltf's JSON read through kine's JSON reader: a .gltf
// that glTF readers take but that is not strict JSON (a key twice) is exit 2, naming the
// file, the line and the column, and nothing is written.
TEST(ViewCli, AGltfsJsonIsNamedAtItsLineAndColumn) {
  const std::string dir = work("duplicate_key");
  fs::copy_file(kCharacter + "textured_character.bin", dir + "/textured_character.bin", fs::copy_options::overwrite_existing);
  const std::string gltf = slurpFile(kCharacter + "textured_character.gltf");
  ASSERT_EQ(gltf[0], '{');
  const std::string text = "{\"extras\": {\"note\": 1},\n  \"extras\": {\"note\": 2},\n" + gltf.substr(1);
  writeText(dir + "/character.gltf", text);
  const auto r = runKine("view " + dir + "/character.gltf -o " + dir + "/out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(errorLine(r.err).find(dir + "/character.gltf:2:3: expected each key once in an object, found \"extras\" again (first at 1:2)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/model.glb"));
}

TEST(ViewCli, AGltfsImageFilesArePackedAsTheImagesTheyAre) {
  for (const char* format : {"png", "jpg"}) {
    const std::string dir = work(std::string("good_") + format);
    const std::string bytes = image(format);
    ASSERT_GT(bytes.size(), 16u) << format;
    fs::create_directories(dir + "/tex");
    writeText(dir + "/tex/skin." + format, bytes);
    // A misleading extension: the type comes from the bytes, not the name.
    const std::string input = characterWithImage(dir, std::string("tex/skin.") + format);
    const auto r = runKine("view " + input + " -o " + dir + "/out");
    ASSERT_EQ(r.status, 0) << format << ": " << r.err;
    const std::string glb = slurpFile(dir + "/out/model.glb");
    EXPECT_NE(glb.find(bytes), std::string::npos) << format << ": the image's bytes are in the page's model";
    const nlohmann::json doc = glbJson(glb);
    EXPECT_EQ(doc["images"][0]["mimeType"], std::string(format) == "png" ? "image/png" : "image/jpeg") << format;
    EXPECT_FALSE(doc["images"][0].contains("uri")) << format;
  }
  // A percent-encoded name inside the folder is the same file.
  const std::string dir = work("good_percent");
  writeText(dir + "/my skin.png", image("png"));
  const auto r = runKine("view " + characterWithImage(dir, "my%20skin.png") + " -o " + dir + "/out");
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(ViewCli, ImagesThatAreNotRegularFilesInsideTheFolderOrNotImagesAreRefused) {
  const std::string outside = work("outside");
  writeText(outside + "/secret.txt", kSecret + "\n");
  writeText(outside + "/real.png", image("png"));  // a real image, but another folder's
  fs::create_directories(outside + "/folder");
  writeText(outside + "/folder/skin.png", image("png"));

  const std::vector<Refused> cases = {
      {"symlink_to_a_secret", "that 'skin.png' is a symbolic link"},
      {"symlink_to_an_image_outside", "that 'skin.png' is a symbolic link"},
      {"symlink_inside_the_folder", "that 'skin.png' is a symbolic link"},
      {"symlinked_folder", "that 'linked' is a symbolic link"},
      {"dot_dot", "a path that leaves the folder ('..')"},
      {"percent_dot_dot", "a path that leaves the folder ('..')"},
      {"absolute", "an absolute path"},
      {"file_scheme", "a URI with a scheme ('file:')"},
      {"not_an_image", "to name a PNG or JPEG image that decodes"},
      {"png_signature_only", "to name a PNG or JPEG image that decodes"},
      {"fifo", "that 'skin.png' is a FIFO"},
      {"folder", "that 'skin.png' is a directory"},
      {"missing", "no 'skin.png' there"},
  };
  for (const Refused& c : cases) {
    const std::string dir = work(c.name);
    const std::string n = c.name;
    std::string uri = "skin.png";
    if (n == "symlink_to_a_secret") fs::create_symlink(outside + "/secret.txt", dir + "/skin.png");
    if (n == "symlink_to_an_image_outside") fs::create_symlink(outside + "/real.png", dir + "/skin.png");
    if (n == "symlink_inside_the_folder") {
      writeText(dir + "/real.png", image("png"));
      fs::create_symlink("real.png", dir + "/skin.png");
    }
    if (n == "symlinked_folder") {
      fs::create_directory_symlink(outside + "/folder", dir + "/linked");
      uri = "linked/skin.png";
    }
    if (n == "dot_dot") uri = "../outside/real.png";
    if (n == "percent_dot_dot") uri = "%2e%2e/outside/real.png";
    if (n == "absolute") uri = outside + "/real.png";
    if (n == "file_scheme") uri = "file://" + outside + "/real.png";
    if (n == "not_an_image") writeText(dir + "/skin.png", kSecret + " is text, not an image\n");
    if (n == "png_signature_only") writeText(dir + "/skin.png", std::string("\x89PNG\r\n\x1a\n", 8) + kSecret);
    if (n == "fifo") {
      ASSERT_EQ(::mkfifo((dir + "/skin.png").c_str(), 0600), 0);  // no writer: a read would block
    }
    if (n == "folder") fs::create_directories(dir + "/skin.png");
    const std::string input = characterWithImage(dir, uri);
    const auto r = runKine("view " + input + " -o " + dir + "/out");
    EXPECT_EQ(r.status, 2) << n << ": " << r.err;
    const std::string error = errorLine(r.err);
    EXPECT_EQ(error.rfind("kine view: " + input + ": expected image 0's URI", 0), 0u) << n << ": " << r.err;
    EXPECT_NE(error.find(c.expected), std::string::npos) << n << ": " << r.err;
    EXPECT_EQ(r.err.find("kine view:"), r.err.rfind("kine view:")) << n << ": one error line: " << r.err;
    EXPECT_EQ((r.out + r.err).find(kSecret), std::string::npos) << n << ": another file's bytes in a message";
    EXPECT_FALSE(fs::exists(dir + "/out")) << n << ": nothing is written";
  }
}

TEST(ViewCli, BuffersFollowTheSameRule) {
  const std::string outside = work("buffer_outside");
  fs::copy_file(kCharacter + "textured_character.bin", outside + "/textured_character.bin");
  fs::create_directories(outside + "/folder");
  fs::copy_file(kCharacter + "textured_character.bin", outside + "/folder/textured_character.bin");
  // kine's glTF reader, which reads the file first, refuses each by the same rule and message.
  const std::vector<Refused> cases = {
      {"buffer_symlink_outside", "textured_character.bin"},
      {"buffer_symlink_inside", "expected buffer 0's URI 'textured_character.bin' to name a regular file inside the glTF's folder, found that "
                                "'textured_character.bin' is a symbolic link"},
      {"buffer_symlinked_folder", "linked/textured_character.bin"},
  };
  for (const Refused& c : cases) {
    const std::string dir = work(c.name);
    const std::string n = c.name;
    writeText(dir + "/skin.png", image("png"));
    const std::string input = characterWithImage(dir, "skin.png");
    fs::remove(dir + "/textured_character.bin");
    if (n == "buffer_symlink_outside") fs::create_symlink(outside + "/textured_character.bin", dir + "/textured_character.bin");
    if (n == "buffer_symlink_inside") {
      fs::copy_file(kCharacter + "textured_character.bin", dir + "/real.bin");
      fs::create_symlink("real.bin", dir + "/textured_character.bin");
    }
    if (n == "buffer_symlinked_folder") {
      fs::create_directory_symlink(outside + "/folder", dir + "/linked");
      nlohmann::json gltf = nlohmann::json::parse(slurpFile(input));
      gltf["buffers"][0]["uri"] = "linked/textured_character.bin";
      writeText(input, gltf.dump());
    }
    const auto r = runKine("view " + input + " -o " + dir + "/out");
    EXPECT_EQ(r.status, 2) << n << ": " << r.err;
    const std::string error = errorLine(r.err);
    EXPECT_EQ(error.rfind("kine view: " + input + ": expected ", 0), 0u) << n << ": " << r.err;
    EXPECT_NE(error.find(c.expected), std::string::npos) << n << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << n << ": nothing is written";
  }
}

// Every command reads a .gltf's buffers by that rule, not only view: a buffer linked out of the
// folder, or linked inside it, is exit 2 naming the file and the URI, with nothing written.
TEST(ViewCli, EveryCommandReadsBuffersByTheSameRule) {
  const std::string outside = work("every_command_outside");
  fs::copy_file(kCharacter + "textured_character.bin", outside + "/textured_character.bin");
  const std::string walk = std::string(KINE_TEST_DATA) + "/foreign/walk_blender.bvh";
  for (const char* link : {"out", "in"}) {
    const std::string dir = work(std::string("every_command_") + link);
    writeText(dir + "/skin.png", image("png"));
    const std::string input = characterWithImage(dir, "skin.png");
    fs::remove(dir + "/textured_character.bin");
    if (std::string(link) == "out") {
      fs::create_symlink(outside + "/textured_character.bin", dir + "/textured_character.bin");
    } else {
      fs::copy_file(kCharacter + "textured_character.bin", dir + "/real.bin");
      fs::create_symlink("real.bin", dir + "/textured_character.bin");
    }
    const std::vector<std::string> commands = {"inspect " + input, "convert " + input + " -o " + dir + "/out.bvh",
                                               "retarget " + walk + " --to " + input + " -o " + dir + "/out.gltf",
                                               "learn --character " + input + " --epochs 10 --out " + dir + "/out"};
    for (const std::string& command : commands) {
      const auto r = runKine(command);
      EXPECT_EQ(r.status, 2) << link << " " << command << ": " << r.err;
      EXPECT_NE(errorLine(r.err).find(input + ": expected buffer 0's URI 'textured_character.bin' to name a regular file inside the glTF's folder, found that "
                                      "'textured_character.bin' is a symbolic link"),
                std::string::npos)
          << link << " " << command << ": " << r.err;
      EXPECT_EQ(r.out.find(kSecret), std::string::npos);
    }
    EXPECT_FALSE(fs::exists(dir + "/out.bvh"));
    EXPECT_FALSE(fs::exists(dir + "/out.gltf"));
    EXPECT_FALSE(fs::exists(dir + "/out.bin"));
  }
}

// The curve.csv beside an action.json is read for the page too: a link there is not followed,
// and a curve that does not parse is said with a short, escaped excerpt of its own.
TEST(ViewCli, ACurveBesideAnActionIsNotFollowedThroughALink) {
  const std::string dir = work("curve");
  ASSERT_EQ(runKine("learn --epochs 400 --seed 1 --out " + dir + "/learn").status, 0);
  const std::string secret = dir + "/secret.csv";
  writeText(secret, "epoch,actions,average_actions,greedy_length,elapsed_seconds\n1," + kSecret + ",1,1,0\n");
  fs::remove(dir + "/learn/curve.csv");
  fs::create_symlink(secret, dir + "/learn/curve.csv");
  const auto linked = runKine("view " + dir + "/learn/action.json -o " + dir + "/out");
  ASSERT_EQ(linked.status, 0) << linked.err;
  EXPECT_NE(linked.err.find("found a symbolic link; the page shows no learning curve"), std::string::npos) << linked.err;
  EXPECT_EQ(slurpFile(dir + "/out/index.html").find(kSecret), std::string::npos);
  EXPECT_EQ(linked.err.find(kSecret), std::string::npos);
  // Its own bad curve: the excerpt is at most 40 bytes, control characters escaped.
  fs::remove(dir + "/learn/curve.csv");
  writeText(dir + "/learn/curve.csv", "epoch,actions,average_actions,greedy_length,elapsed_seconds\n1,x\x1b[31mred,1,1,0\n");
  const auto bad = runKine("view " + dir + "/learn/action.json -o " + dir + "/out2");
  ASSERT_EQ(bad.status, 0) << bad.err;
  EXPECT_NE(bad.err.find("found 'x\\u001b[31mred'"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.err.find('\x1b'), std::string::npos) << bad.err;
}

}  // namespace
