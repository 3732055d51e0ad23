// formats/atomic_file.h: a failed write leaves the old file as it was and nothing new; devices
// and FIFOs are written through, never replaced; symlinks are followed and stay links.
#include "formats/atomic_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace kine::formats {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test and process (ctest runs the cases in parallel processes).
class AtomicFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir() + "atomic_" + testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
           std::to_string(::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (mounted_) ::umount2(mount_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  // A 64 KiB tmpfs inside the test folder, or "" when this process may not mount one.
  std::string smallDisk() {
    mount_ = path("small");
    fs::create_directories(mount_);
    if (::mount("tmpfs", mount_.c_str(), "tmpfs", 0, "size=64k") != 0) return "";
    mounted_ = true;
    return mount_;
  }

  std::string dir_, mount_;
  bool mounted_ = false;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The names in a folder, sorted: a leftover temporary shows up here.
std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

using Names = std::vector<std::string>;

const std::string kBig(1 << 20, 'x');  // 1 MiB: more than the small disk holds

TEST_F(AtomicFile, ReplacesTheFileWholeAndLeavesNoTemporary) {
  spit(path("out.txt"), "old contents that are longer than the new ones");
  writeFileAtomically(path("out.txt"), "new");
  EXPECT_EQ(slurp(path("out.txt")), "new");
  EXPECT_EQ(listing(dir_), Names{"out.txt"});
  writeFileAtomically(path("streamed.txt"), [](std::ostream& out) { out << "streamed " << 42; });
  EXPECT_EQ(slurp(path("streamed.txt")), "streamed 42");
  EXPECT_EQ(listing(dir_), (Names{"out.txt", "streamed.txt"}));
}

TEST_F(AtomicFile, KeepsTheReplacedFilesPermissions) {
  spit(path("out.txt"), "old");
  fs::permissions(path("out.txt"), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  writeFileAtomically(path("out.txt"), "new");
  EXPECT_EQ(fs::status(path("out.txt")).permissions(), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST_F(AtomicFile, AWriterThatThrowsMidwayLeavesTheOldFileAndNoTemporary) {
  spit(path("out.bvh"), "old");
  EXPECT_THROW(writeFileAtomically(path("out.bvh"),
                                   [](std::ostream& out) {
                                     out << kBig;  // past the buffer: bytes already on the disk
                                     throw std::invalid_argument("bad option found halfway");
                                   }),
               std::invalid_argument);
  EXPECT_EQ(slurp(path("out.bvh")), "old");
  EXPECT_EQ(listing(dir_), Names{"out.bvh"});
}

TEST_F(AtomicFile, AFullDiskLeavesTheOldFileAndNoTemporary) {
  const std::string disk = smallDisk();
  if (disk.empty()) GTEST_SKIP() << "cannot mount a 64 KiB tmpfs here (needs root and CAP_SYS_ADMIN): " << std::strerror(errno);
  spit(disk + "/out.bvh", "old");
  try {
    writeFileAtomically(disk + "/out.bvh", kBig);
    FAIL() << "writing 1 MiB to a 64 KiB disk succeeded";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + disk + "/out.bvh: " + std::strerror(ENOSPC));
  }
  EXPECT_EQ(slurp(disk + "/out.bvh"), "old");
  EXPECT_EQ(listing(disk), Names{"out.bvh"});
  // The streamed form, and a file that did not exist before: nothing is left.
  EXPECT_THROW(writeFileAtomically(disk + "/new.bvh", [](std::ostream& out) { out << kBig; }), OutputError);
  EXPECT_EQ(slurp(disk + "/out.bvh"), "old");
  EXPECT_EQ(listing(disk), Names{"out.bvh"});
}

TEST_F(AtomicFile, AMissingFolderNamesThePath) {
  try {
    writeFileAtomically(path("no/such/folder/out.txt"), "x");
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + path("no/such/folder/out.txt") + ": " + std::strerror(ENOENT));
  }
  EXPECT_EQ(listing(dir_), Names{});
}

TEST_F(AtomicFile, WritesThroughDevicesAndReportsTheirErrors) {
  // Our own nodes for /dev/full and /dev/null: a regression then replaces these, not the system's.
  if (::mknod(path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0 ||
      ::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "cannot make device nodes here (needs CAP_MKNOD): " << std::strerror(errno);
  }
  fs::create_symlink("full", path("link-to-full"));
  for (const char* name : {"full", "link-to-full"}) {
    try {
      writeFileAtomically(path(name), "bytes");
      FAIL() << name << ": writing to /dev/full succeeded";
    } catch (const OutputError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot write " + path(name) + ": " + std::strerror(ENOSPC)) << name;
    }
    EXPECT_THROW(writeFileAtomically(path(name), [](std::ostream& out) { out << "x"; }), OutputError) << name;
  }
  writeFileAtomically(path("null"), kBig);
  writeFileAtomically(path("null"), [](std::ostream& out) { out << kBig; });
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(path("full"))));
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(path("null"))));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(path("link-to-full"))));
  EXPECT_EQ(listing(dir_), (Names{"full", "link-to-full", "null"}));
  EXPECT_TRUE(isSpecialFile(path("link-to-full")));
}

TEST_F(AtomicFile, WritesThroughAFifo) {
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0) << std::strerror(errno);
  std::string received;
  std::thread reader([&] { received = slurp(path("pipe")); });
  writeFileAtomically(path("pipe"), kBig);
  reader.join();
  EXPECT_EQ(received, kBig);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(path("pipe"))));
  EXPECT_EQ(listing(dir_), Names{"pipe"});
}

TEST_F(AtomicFile, FollowsSymlinksAndTheLinksStayLinks) {
  fs::create_directories(path("real"));
  fs::create_directories(path("links"));
  spit(path("real/out.txt"), "old");
  fs::create_symlink("../real/out.txt", path("links/relative"));
  fs::create_symlink(path("links/relative"), path("links/chain"));
  fs::create_symlink("../real/new.txt", path("links/dangling"));
  writeFileAtomically(path("links/relative"), "one");
  EXPECT_EQ(slurp(path("real/out.txt")), "one");
  writeFileAtomically(path("links/chain"), [](std::ostream& out) { out << "two"; });
  EXPECT_EQ(slurp(path("real/out.txt")), "two");
  writeFileAtomically(path("links/dangling"), "three");
  EXPECT_EQ(slurp(path("real/new.txt")), "three");
  for (const char* link : {"links/relative", "links/chain", "links/dangling"}) {
    EXPECT_TRUE(fs::is_symlink(fs::symlink_status(path(link)))) << link;
  }
  EXPECT_EQ(listing(path("links")), (Names{"chain", "dangling", "relative"}));
  EXPECT_EQ(listing(path("real")), (Names{"new.txt", "out.txt"}));
  EXPECT_EQ(resolveOutputPath(path("links/chain")), path("links/../real/out.txt"));
  // A loop of links is an error, not a hang.
  fs::create_symlink("loop-b", path("loop-a"));
  fs::create_symlink("loop-a", path("loop-b"));
  EXPECT_THROW(writeFileAtomically(path("loop-a"), "x"), OutputError);
}

TEST_F(AtomicFile, FilesWrittenTogetherAllAppear) {
  spit(path("door.gltf"), "old json");
  writeFilesAtomically({{path("door.bin"), "new bin"}, {path("door.gltf"), "new json"}});
  EXPECT_EQ(slurp(path("door.bin")), "new bin");
  EXPECT_EQ(slurp(path("door.gltf")), "new json");
  EXPECT_EQ(listing(dir_), (Names{"door.bin", "door.gltf"}));
}

TEST_F(AtomicFile, FilesWrittenTogetherOnAFullDiskLeaveTheOldOnesAndNothingNew) {
  const std::string disk = smallDisk();
  if (disk.empty()) GTEST_SKIP() << "cannot mount a 64 KiB tmpfs here (needs root and CAP_SYS_ADMIN): " << std::strerror(errno);
  spit(disk + "/door.bin", "old bin");
  spit(disk + "/door.gltf", "old json");
  // The small .bin fits; the .gltf after it does not.
  EXPECT_THROW(writeFilesAtomically({{disk + "/door.bin", "new bin"}, {disk + "/door.gltf", kBig}}), OutputError);
  EXPECT_EQ(slurp(disk + "/door.bin"), "old bin");
  EXPECT_EQ(slurp(disk + "/door.gltf"), "old json");
  EXPECT_EQ(listing(disk), (Names{"door.bin", "door.gltf"}));
  // Neither existed: neither appears.
  EXPECT_THROW(writeFilesAtomically({{disk + "/x.bin", "bin"}, {disk + "/x.gltf", kBig}}), OutputError);
  EXPECT_EQ(listing(disk), (Names{"door.bin", "door.gltf"}));
}

TEST_F(AtomicFile, FilesWrittenTogetherUndoARenameThatFailsMidway) {
  spit(path("door.bin"), "old bin");
  fs::create_directories(path("door.gltf"));  // the second rename fails: a folder is in the way
  EXPECT_THROW(writeFilesAtomically({{path("door.bin"), "new bin"}, {path("door.gltf"), "new json"}}), OutputError);
  EXPECT_EQ(slurp(path("door.bin")), "old bin");
  EXPECT_TRUE(fs::is_directory(path("door.gltf")));
  EXPECT_EQ(listing(dir_), (Names{"door.bin", "door.gltf"}));
  // A first file that did not exist is removed again.
  EXPECT_THROW(writeFilesAtomically({{path("new.bin"), "new bin"}, {path("door.gltf"), "new json"}}), OutputError);
  EXPECT_EQ(listing(dir_), (Names{"door.bin", "door.gltf"}));
}

TEST_F(AtomicFile, FilesWrittenTogetherWithAMissingFolderWriteNothing) {
  spit(path("door.bin"), "old bin");
  EXPECT_THROW(writeFilesAtomically({{path("door.bin"), "new bin"}, {path("no/such/door.gltf"), "new json"}}), OutputError);
  EXPECT_EQ(slurp(path("door.bin")), "old bin");
  EXPECT_EQ(listing(dir_), Names{"door.bin"});
}

TEST_F(AtomicFile, FilesWrittenTogetherRefuseAFifo) {
  ASSERT_EQ(::mkfifo(path("door.bin").c_str(), 0600), 0) << std::strerror(errno);
  EXPECT_THROW(writeFilesAtomically({{path("door.bin"), "bin"}, {path("door.gltf"), "json"}}), OutputError);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(path("door.bin"))));
  EXPECT_EQ(listing(dir_), Names{"door.bin"});
}

}  // namespace
}  // namespace kine::formats
