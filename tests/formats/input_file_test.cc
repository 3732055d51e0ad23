// Opening input files for every reader: regular files only (a FIFO never blocks, a device or
// folder is refused, also behind a symlink), and the size cap from KINE_MAX_INPUT_BYTES.
#include "formats/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <optional>

#include <gtest/gtest.h>

#include "formats/input_error.h"

namespace kine::formats {
namespace {

namespace fs = std::filesystem;

std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A fresh folder per test, removed afterwards.
class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("kine-json-input-" + std::to_string(::getpid()) + "-" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ::unsetenv("KINE_MAX_INPUT_BYTES");
    fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(InputFiles, ARegularFileIsReadWhole) {
  const std::string text("{\"a\": 1}\n\0tail", 15);
  EXPECT_EQ(readText(write("a.json", text)), text);
  EXPECT_EQ(readText(write("empty.json", "")), "");
}

TEST_F(InputFiles, AMissingFileCannotBeOpened) {
  const std::string p = path("missing.json");
  EXPECT_EQ(error([&] { readText(p); }).rfind(p + ": cannot open the file (", 0), 0u) << error([&] { readText(p); });
}

// The old reader (std::ifstream) blocked in open() until a writer came; if this one does, the
// test opens a writer itself so that it ends, and fails.
TEST_F(InputFiles, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = path("pipe.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto reading = std::async(std::launch::async, [&] { return error([&] { readText(fifo); }); });
  if (reading.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer >= 0) ::close(writer);
    ADD_FAILURE() << "readText blocked on a FIFO";
  }
  EXPECT_EQ(reading.get(), fifo + ": expected a regular file, found a FIFO");
}

TEST_F(InputFiles, ADirectoryIsRefused) {
  fs::create_directories(path("folder.json"));
  EXPECT_EQ(error([&] { readText(path("folder.json")); }), path("folder.json") + ": expected a regular file, found a directory");
}

TEST_F(InputFiles, DevicesAreRefusedAlsoBehindASymlink) {
  EXPECT_EQ(error([&] { readText("/dev/null"); }), "/dev/null: expected a regular file, found a character device");
  // /dev/zero would read until memory runs out: the link's target is what counts.
  const std::string link = path("zero.json");
  fs::create_symlink("/dev/zero", link);
  EXPECT_EQ(error([&] { readText(link); }), link + ": expected a regular file, found a character device");
  // A link to a regular file is read.
  const std::string target = write("real.json", "[1]");
  fs::create_symlink(target, path("link.json"));
  EXPECT_EQ(readText(path("link.json")), "[1]");
}

TEST_F(InputFiles, TheSizeCapComesFromTheEnvironment) {
  EXPECT_EQ(kDefaultMaxInputBytes, std::uint64_t{2147483648});
  EXPECT_EQ(maxInputBytes(), kDefaultMaxInputBytes);
  const std::string ten = write("ten.json", "[1,2,3,45]");
  const std::string eleven = write("eleven.json", "[1,2,3,456]");
  ASSERT_EQ(::setenv("KINE_MAX_INPUT_BYTES", "10", 1), 0);
  EXPECT_EQ(maxInputBytes(), 10u);
  EXPECT_EQ(readText(ten), "[1,2,3,45]");  // at the cap is allowed
  EXPECT_EQ(error([&] { readText(eleven); }),
            eleven + ": expected a file of at most 10 bytes (KINE_MAX_INPUT_BYTES), found 11 bytes");
}

TEST_F(InputFiles, ABadSizeCapIsAnError) {
  const std::string file = write("a.json", "[]");
  for (const char* value : {"abc", "0", "-1", "10k", "99999999999999999999999"}) {
    ASSERT_EQ(::setenv("KINE_MAX_INPUT_BYTES", value, 1), 0);
    EXPECT_EQ(error([&] { readText(file); }),
              std::string("KINE_MAX_INPUT_BYTES: expected a whole number of bytes, at least 1, found '") + value + "'")
        << value;
  }
}

}  // namespace
}  // namespace kine::formats
