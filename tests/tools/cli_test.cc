// The kine executable as a user runs it: exit status, stdout and stderr.
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct CommandResult {
  int status = -1;
  std::string out, err;
};

CommandResult run(const std::string& args) {
  const std::string errFile = testing::TempDir() + "kine_cli_stderr.txt";
  const std::string command = std::string(KINE_BINARY) + " " + args + " 2>" + errFile;
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(errFile);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, Version) {
  const CommandResult r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, std::string("kine ") + KINE_VERSION + "\n");
}

TEST(Cli, SkeletonTreeListsTheBiped) {
  const CommandResult r = run("skeleton");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Bip01 L UpperArm"), std::string::npos);
  EXPECT_NE(r.out.find("29 joints"), std::string::npos);
  EXPECT_NE(r.out.find("flexion 0..150"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST(Cli, SkeletonJsonFollowsTheContract) {
  const CommandResult r = run("skeleton --height 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["height"].get<double>(), 2.0);
  ASSERT_EQ(j["joints"].size(), 29u);
  for (std::size_t i = 0; i < j["joints"].size(); ++i) {
    const auto& joint = j["joints"][i];
    EXPECT_LT(joint["parent"].get<int>(), static_cast<int>(i));
    EXPECT_EQ(joint["offset"].size(), 3u);
    EXPECT_TRUE(joint.contains("dofs"));
    EXPECT_TRUE(joint.contains("box"));
  }
  // The head's top sits at the height.
  double y = 0;
  for (int k = static_cast<int>(j["joints"].size()) - 1, idx = -1; k >= 0; --k) {
    if (j["joints"][k]["name"] == "Bip01 HeadNub") idx = k;
    if (idx == k) {
      y += j["joints"][k]["offset"][1].get<double>();
      idx = j["joints"][k]["parent"].get<int>();
      if (idx < 0) break;
      k = idx + 1;
    }
  }
  EXPECT_NEAR(y, 2.0, 1e-5);
}

struct BadCase {
  const char* args;
  const char* fragment;
};

TEST(Cli, BadOptionsGiveOneLineAndExitTwo) {
  const BadCase cases[] = {
      {"skeleton --height 0", "--height"},
      {"skeleton --height 3.5", "(0, 3]"},
      {"skeleton --height tall", "tall"},
      {"skeleton --spine-links 7", "--spine-links"},
      {"skeleton --fingers 6", "--fingers"},
      {"skeleton --bogus", "--bogus"},
      {"skeleton --root-name 'Bip 01'", "root_name"},
      {"frobnicate", "frobnicate"},
      {"learn --control fk7", "fk7"},
      {"learn --epochs 0", "epochs"},
      {"learn --variants 0", "--variants"},
      {"learn --out /proc/kine-cannot-exist", "cannot write to /proc/kine-cannot-exist"},
      {"learn --character /nonexistent.json", "/nonexistent.json"},
      {"learn --door ajar", "ajar"},
      {"", "subcommand"},
  };
  for (const BadCase& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Cli, LearnWritesTheSameBytesForTheSameSeed) {
  const std::string a = testing::TempDir() + "learn_a", b = testing::TempDir() + "learn_b";
  const CommandResult ra = run("learn --seed 3 --variants 2 --out " + a);
  const CommandResult rb = run("learn --seed 3 --variants 2 --out " + b);
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  for (const char* f : {"/action.json", "/action-2.json", "/curve.svg"}) {
    const std::string x = slurp(a + f), y = slurp(b + f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, y) << f;
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(a + "/action.json"));
  EXPECT_EQ(j["format"], "kine-action");
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_NE(ra.out.find("solved in"), std::string::npos) << ra.out;
  // The CSV differs only in its elapsed-time column.
  EXPECT_EQ(slurp(a + "/curve.csv").substr(0, 40), slurp(b + "/curve.csv").substr(0, 40));
}

TEST(Cli, LearnJsonSummaryHasTheContractKeys) {
  const CommandResult r = run("learn --control ik --json --out " + testing::TempDir() + "learn_ik");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"states", "actions_per_state", "epochs_to_solution", "solution_length", "wall_seconds", "solved"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["states"], 32768);
  EXPECT_EQ(j["actions_per_state"], 8);
  EXPECT_TRUE(j["solved"].get<bool>());
}

TEST(Cli, UnsolvedExitsOneAndStillWritesTheBestAttempt) {
  const std::string dir = testing::TempDir() + "learn_unsolved";
  const CommandResult r = run("learn --epochs 3 --out " + dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not solved within 3 epochs"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/action.json"));
  EXPECT_FALSE(j["solved"].get<bool>());
  EXPECT_FALSE(slurp(dir + "/curve.svg").empty());
}

TEST(Cli, ReproduceReportsOursBesideThePapers) {
  const CommandResult r = run("reproduce --json --out " + testing::TempDir() + "reproduce");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 3u);
  for (const auto& row : j["rows"]) {
    for (const char* key : {"control", "states", "actions_per_state", "epochs_to_solution", "solution_length", "wall_seconds"}) {
      EXPECT_TRUE(row.contains(key)) << key;
      EXPECT_TRUE(row["paper"].contains(key) || std::string(key) == "control") << key;
    }
  }
  EXPECT_EQ(j["rows"][2]["control"], "fk6");
  EXPECT_GE(j["rows"][2]["states"].get<int>(), 2000000);
}

TEST(Cli, DemoWritesTheActionAndCurve) {
  const std::string dir = testing::TempDir() + "demo";
  const CommandResult r = run("demo --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(slurp(dir + "/action.json").empty());
  EXPECT_FALSE(slurp(dir + "/curve.svg").empty());
}

}  // namespace
