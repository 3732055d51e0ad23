// kine batch as a user runs it: a manifest expanded into jobs, run on a pool of threads, run
// again (skipped while the inputs are unchanged, rerun when they change), failures listed,
// bad manifests refused with the file and key named, and the whole batch run by a real
// single-node Slurm cluster as a job array.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/cli_run.h"
#include "tests/tools/slurm_cluster.h"
#include "tools/batch_hash.h"

namespace {

namespace fs = std::filesystem;
using kine_test::runKine;
using kine_test::slurpFile;

const std::string kData = std::string(KINE_TEST_DATA) + "/batch/";

std::string work(const std::string& name) {
  const std::string d = testing::TempDir() + "kine_batch_cli_" + std::to_string(::getpid()) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json readJson(const std::string& path) { return nlohmann::json::parse(slurpFile(path)); }

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// `text` with its "@" removed, and the "line:column" where the "@" stood (counted here,
// independently of kine's reader).
std::pair<std::string, std::string> markedText(const std::string& text) {
  const std::size_t at = text.find('@');
  int line = 1, column = 1;
  for (std::size_t k = 0; k < at; ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {text.substr(0, at) + text.substr(at + 1), std::to_string(line) + ":" + std::to_string(column)};
}

// Every job's output bytes, by job folder, for comparing runs.
std::map<std::string, std::string> outputs(const std::string& dir, const std::vector<std::string>& names = {"action.json", "done.json"}) {
  std::map<std::string, std::string> files;
  const nlohmann::json plan = readJson(dir + "/jobs.json");  // alive through the loop
  for (const auto& job : plan["jobs"]) {
    for (const std::string& name : names) files[job["out"].get<std::string>() + "/" + name] = slurpFile(dir + "/" + job["out"].get<std::string>() + "/" + name);
  }
  return files;
}

// Every job's marker, by job folder, without the record of curve.csv (whose time column
// differs between runs); each other record checked against the file it names.
std::map<std::string, nlohmann::json> markersBesideTheirTimes(const std::string& dir) {
  std::map<std::string, nlohmann::json> markers;
  const nlohmann::json plan = readJson(dir + "/jobs.json");
  for (const auto& job : plan["jobs"]) {
    const std::string out = job["out"].get<std::string>();
    nlohmann::json marker = readJson(dir + "/" + out + "/done.json");
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& o : marker["outputs"]) {
      const std::string bytes = slurpFile(dir + "/" + out + "/" + o["file"].get<std::string>());
      EXPECT_EQ(o["bytes"], bytes.size()) << out << "/" << o["file"];
      EXPECT_EQ(o["sha256"], kine::cli::sha256Hex(bytes)) << out << "/" << o["file"];
      if (o["file"] != "curve.csv") kept.push_back(o);
    }
    marker["outputs"] = kept;
    markers[out] = marker;
  }
  return markers;
}

TEST(BatchHash, Sha256MatchesTheStandardsTestVectors) {
  // FIPS 180-4 / NIST examples, an independent truth for the hash done markers hold.
  EXPECT_EQ(kine::cli::sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(kine::cli::sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(kine::cli::sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(kine::cli::sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Fed in pieces of every size, the same digest.
  const std::string text = "The quick brown fox jumps over the lazy dog, and then some more bytes to cross a block or two of 64.";
  for (std::size_t piece = 1; piece <= 70; ++piece) {
    kine::cli::Sha256 h;
    for (std::size_t k = 0; k < text.size(); k += piece) h.add(std::string_view(text).substr(k, piece));
    EXPECT_EQ(h.hex(), kine::cli::sha256Hex(text)) << "pieces of " << piece;
  }
}

TEST(BatchCli, PlanExpandsTheManifestIntoNumberedJobs) {
  const std::string dir = work("plan");
  const auto r = runKine("batch plan " + kData + "small.json -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("4 jobs (2 characters x 1 action x 2 variants)"), std::string::npos) << r.out;
  const nlohmann::json plan = readJson(dir + "/jobs.json");
  EXPECT_EQ(plan["format"], "kine-batch-jobs");
  EXPECT_EQ(plan["kine"], KINE_VERSION);
  ASSERT_EQ(plan["jobs"].size(), 4u);
  std::set<std::uint64_t> seeds;
  std::vector<std::string> outs;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(plan["jobs"][k]["index"], k);
    seeds.insert(plan["jobs"][k]["seed"].get<std::uint64_t>());
    outs.push_back(plan["jobs"][k]["out"]);
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_EQ(outs, (std::vector<std::string>{"jobs/short/door-fk/v1", "jobs/short/door-fk/v2", "jobs/rig/door-fk/v1", "jobs/rig/door-fk/v2"}));
  // The manifest's paths are relative to its folder; jobs.json keeps them as written and the folder.
  EXPECT_EQ(plan["characters"][1]["file"], "../cmu_like.bvh");
  EXPECT_EQ(fs::path(plan["folder"].get<std::string>()), fs::absolute(fs::path(kData)).lexically_normal().parent_path());
  // The BVH rig's units were given: nothing guessed, nothing said.
  EXPECT_EQ(r.err, "");
  // The README's crowd: 8 characters (Bipeds and rigs from BVH and glTF) x 2 controls x 3 variants.
  const auto crowd = runKine("batch plan " + kData + "crowd.json -o " + work("plan_crowd"));
  ASSERT_EQ(crowd.status, 0) << crowd.err;
  EXPECT_NE(crowd.out.find("48 jobs (8 characters x 2 actions x 3 variants)"), std::string::npos) << crowd.out;
}

TEST(BatchCli, SeedsDependOnNamesNotOnTheManifestsOrder) {
  const std::string a = work("order_a"), b = work("order_b");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + a).status, 0);
  ASSERT_EQ(runKine("batch plan " + kData + "swapped.json -o " + b).status, 0);
  std::map<std::string, std::uint64_t> seedsA, seedsB;
  const nlohmann::json planA = readJson(a + "/jobs.json"), planB = readJson(b + "/jobs.json");
  for (const auto& j : planA["jobs"]) seedsA[j["out"]] = j["seed"];
  for (const auto& j : planB["jobs"]) seedsB[j["out"]] = j["seed"];
  EXPECT_EQ(seedsA, seedsB);
  EXPECT_NE(readJson(a + "/jobs.json")["jobs"][0]["out"], readJson(b + "/jobs.json")["jobs"][0]["out"]);
}

TEST(BatchCli, RunWritesEveryJobsOutputsAndARerunSkipsThem) {
  const std::string dir = work("run");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  const auto r = runKine("batch run " + dir + " -j 2 --json");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const nlohmann::json s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["jobs"], 4);
  EXPECT_EQ(s["ran"], 4);
  EXPECT_EQ(s["solved"], 4);
  EXPECT_EQ(s["workers"], 2);
  EXPECT_GT(s["process_peak_rss_bytes"].get<long long>(), 0);
  for (const auto& job : s["results"]) {
    const std::string out = dir + "/" + job["out"].get<std::string>();
    for (const char* f : {"action.json", "curve.csv", "curve.svg", "done.json"}) EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << out << "/" << f;
    // Each job's action file is kine learn's, with the job's own seed.
    const nlohmann::json action = readJson(out + "/action.json");
    EXPECT_EQ(action["format"], "kine-action");
    EXPECT_EQ(action["seed"], job["seed"]);
    EXPECT_TRUE(action["solved"].get<bool>());
    EXPECT_EQ(job["solution_length"], action["stats"]["solution_length"]);
    const nlohmann::json marker = readJson(out + "/done.json");
    EXPECT_EQ(marker["result"], "solved");
    EXPECT_EQ(marker["inputs_hash"].get<std::string>().size(), 64u);
    // A learning job's C++ heap: its Q table of about 12,000 states at least, far below 1 GB.
    EXPECT_GT(job["heap_peak_bytes"].get<long long>(), 12000 * 8);
    EXPECT_LT(job["heap_peak_bytes"].get<long long>(), 1LL << 30);
    // Nothing half-written is left: no temporaries beside the outputs.
    for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename().string().find("kine-tmp"), std::string::npos) << e.path();
  }
  const auto before = outputs(dir);
  const auto again = runKine("batch run " + dir + " --json");
  ASSERT_EQ(again.status, 0) << again.err;
  const nlohmann::json s2 = nlohmann::json::parse(again.out);
  EXPECT_EQ(s2["ran"], 0);
  EXPECT_EQ(s2["skipped"], 4);
  EXPECT_EQ(s2["solved"], 4);
  EXPECT_EQ(outputs(dir), before);
  const auto text = runKine("batch run " + dir);
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("4 solved, 0 failed (4 done before with the same inputs, skipped)"), std::string::npos) << text.out;
}

// "arms": "both" runs the two-arm door task, as kine learn --arm both: each job's action file
// drives both arms; the default action name says so.
TEST(BatchCli, BothArmsRunTheTwoArmDoorTask) {
  const std::string dir = work("arms");
  fs::create_directories(dir);
  std::ofstream(dir + "/arms.json") << R"({"characters": [{"name": "mid", "biped": {"height": 1.75}}],
    "actions": [{"task": "door", "control": "fk", "arms": "both"}], "variants": 2, "seed": 4})";
  ASSERT_EQ(runKine("batch plan " + dir + "/arms.json -o " + dir + "/plan").status, 0);
  const auto r = runKine("batch run " + dir + "/plan --json");
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const nlohmann::json s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["solved"], 2);
  for (const auto& job : s["results"]) {
    const std::string out = dir + "/plan/" + job["out"].get<std::string>();
    EXPECT_NE(out.find("/door-fk-both/"), std::string::npos) << out;
    const nlohmann::json action = readJson(out + "/action.json");
    EXPECT_EQ(action["character"]["arm"], "both");
    EXPECT_EQ(action["stats"]["actions_per_state"], 14);
    EXPECT_TRUE(action["actions"][0]["joints"].contains("Bip01 L UpperArm"));
    EXPECT_TRUE(action["actions"][0]["joints"].contains("Bip01 R UpperArm"));
  }
}

TEST(BatchCli, AProgressLineOnlyOnATerminal) {
  const std::string dir = work("progress");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  const auto piped = runKine("batch run " + dir + " -j 1 --shard 0/2");
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.err, "");
  // util-linux's script(1) gives the command a terminal (its stdout and stderr both).
  const auto tty = kine_test::shell("script -qec '" + std::string(KINE_BINARY) + " batch run " + dir + " -j 1' /dev/null");
  ASSERT_EQ(tty.status, 0) << tty.out;
  EXPECT_NE(tty.out.find("\r\033[Kkine batch run: "), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find(" of 2 jobs finished, 0 failed, "), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("4 solved, 0 failed (2 done before with the same inputs, skipped)"), std::string::npos) << tty.out;
}

TEST(BatchCli, ResultsDoNotDependOnWorkersShardsOrOrder) {
  const std::string one = work("det_one"), two = work("det_two"), sharded = work("det_shards"), swapped = work("det_swapped");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + one).status, 0);
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + two).status, 0);
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + sharded).status, 0);
  ASSERT_EQ(runKine("batch plan " + kData + "swapped.json -o " + swapped).status, 0);
  ASSERT_EQ(runKine("batch run " + one + " -j 1").status, 0);
  ASSERT_EQ(runKine("batch run " + two + " -j 2").status, 0);
  // Two shards, the second first, and then job by job nothing is left.
  const auto second = runKine("batch run " + sharded + " --shard 1/2 --json");
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(nlohmann::json::parse(second.out)["ran"], 2);
  ASSERT_EQ(runKine("batch run " + sharded + " --shard 0/2").status, 0);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(nlohmann::json::parse(runKine("batch run " + sharded + " --index " + std::to_string(k) + " --json").out)["ran"], 0);
  ASSERT_EQ(runKine("batch run " + swapped).status, 0);
  const auto a = outputs(one, {"action.json", "curve.csv"});
  EXPECT_EQ(outputs(two, {"action.json", "curve.csv"}).size(), a.size());
  // action.json holds no time, so it is byte-identical; the curve's time column is not compared,
  // nor the size and hash of curve.csv in the markers (they record what is on disk).
  EXPECT_EQ(outputs(two, {"action.json", "curve.svg"}), outputs(one, {"action.json", "curve.svg"}));
  EXPECT_EQ(outputs(sharded, {"action.json", "curve.svg"}), outputs(one, {"action.json", "curve.svg"}));
  EXPECT_EQ(markersBesideTheirTimes(two), markersBesideTheirTimes(one));
  EXPECT_EQ(markersBesideTheirTimes(sharded), markersBesideTheirTimes(one));
  // The other order numbers the jobs differently: the same files under the same names, markers apart.
  EXPECT_EQ(outputs(swapped, {"action.json"}), outputs(one, {"action.json"}));
}

TEST(BatchCli, AChangedInputRerunsOnlyTheJobsThatReadIt) {
  const std::string dir = work("changed");
  // A manifest of its own beside a scene file of its own, both in the temporary folder.
  writeText(dir + "/room.json", "{\"format\": \"kine-scene\", \"version\": 1, \"door\": {\"wall_distance\": 0.6}}\n");
  writeText(dir + "/manifest.json",
            "{\"characters\": [{\"name\": \"a\", \"biped\": {}}], \"actions\": [{\"name\": \"plain\", \"task\": \"door\"},"
            " {\"name\": \"room\", \"task\": \"door\", \"scene\": \"room.json\"}], \"variants\": 1}\n");
  ASSERT_EQ(runKine("batch plan " + dir + "/manifest.json -o " + dir + "/b").status, 0);
  ASSERT_EQ(runKine("batch run " + dir + "/b").status, 0);
  // The scene's bytes change (its meaning too): the job that reads it is pending again, the other is done.
  writeText(dir + "/room.json", "{\"format\": \"kine-scene\", \"version\": 1, \"door\": {\"wall_distance\": 0.7}}\n");
  const auto st = runKine("batch status " + dir + "/b --json");
  ASSERT_EQ(st.status, 0) << st.err;
  const nlohmann::json status = nlohmann::json::parse(st.out);
  EXPECT_EQ(status["done"], 1);
  EXPECT_EQ(status["pending"], 1);
  ASSERT_EQ(status["pending_jobs"].size(), 1u);
  EXPECT_EQ(status["pending_jobs"][0]["name"], "a/room/v1");
  EXPECT_TRUE(status["pending_jobs"][0]["inputs_changed"].get<bool>());
  const auto r = runKine("batch run " + dir + "/b --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["ran"], 1);
  EXPECT_EQ(s["skipped"], 1);
  EXPECT_FLOAT_EQ(readJson(dir + "/b/jobs/a/room/v1/action.json")["scene"]["wall_distance"].get<float>(), 0.7f);
  EXPECT_EQ(nlohmann::json::parse(runKine("batch status " + dir + "/b --json").out)["done"], 2);
}

TEST(BatchCli, AnInterruptedJobIsNotDoneAndItsLeftoversAreCleared) {
  const std::string dir = work("interrupted");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  ASSERT_EQ(runKine("batch run " + dir + " --index 0").status, 0);
  // What a kill during a write leaves: a hidden temporary, and outputs without a marker.
  const std::string job = dir + "/jobs/short/door-fk/v1";
  fs::remove(job + "/done.json");
  writeText(job + "/.action.json.kine-tmp-99999-0", "{\"half\": ");
  const nlohmann::json status = nlohmann::json::parse(runKine("batch status " + dir + " --json").out);
  EXPECT_EQ(status["done"], 0);
  EXPECT_EQ(status["pending"], 4);
  ASSERT_EQ(runKine("batch run " + dir + " --index 0").status, 0);
  EXPECT_FALSE(fs::exists(job + "/.action.json.kine-tmp-99999-0"));
  EXPECT_TRUE(fs::exists(job + "/done.json"));
  const auto text = runKine("batch status " + dir);
  EXPECT_NE(text.out.find("4 jobs: 1 done, 0 failed, 3 pending"), std::string::npos) << text.out;
}

TEST(BatchCli, FailedJobsAreListedAtTheEndAndTheRunExitsOne) {
  const std::string dir = work("failed");
  ASSERT_EQ(runKine("batch plan " + kData + "mixed.json -o " + dir).status, 0);
  const auto r = runKine("batch run " + dir + " -j 2");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.out.find("1 solved, 2 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("failed: job 1 tall/blocked/v1: unsolvable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("failed: job 2 tall/hurried/v1: not solved within 1 epoch (best attempt in jobs/tall/hurried/v1/action.json)"), std::string::npos) << r.out;
  // The unsolvable job wrote nothing but its marker; the unsolved one its best attempt, marked so.
  EXPECT_FALSE(fs::exists(dir + "/jobs/tall/blocked/v1/action.json"));
  EXPECT_FALSE(readJson(dir + "/jobs/tall/hurried/v1/action.json")["solved"].get<bool>());
  EXPECT_EQ(readJson(dir + "/jobs/tall/hurried/v1/done.json")["result"], "not solved");
  // Learning is deterministic: a rerun with the same inputs does not retry, it says so again.
  const auto again = runKine("batch run " + dir + " --json");
  EXPECT_EQ(again.status, 1);
  EXPECT_EQ(nlohmann::json::parse(again.out)["ran"], 0);
  const nlohmann::json status = nlohmann::json::parse(runKine("batch status " + dir + " --json").out);
  EXPECT_EQ(status["done"], 1);
  EXPECT_EQ(status["failed"], 2);
  EXPECT_EQ(status["pending"], 0);
}

struct BadManifest {
  const char* name;
  const char* text;
  const char* expected;  // in the message, after the file's name
};

TEST(BatchCli, BadManifestsAreRefusedNamingTheFileAndKeyAndNothingIsWritten) {
  const BadManifest cases[] = {
      {"unknown_key", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}], "variant": 2})",
       "expected one of format, version, characters, actions, variants, seed in the file, found \"variant\""},
      {"unknown_character_key", R"({"characters": [{"name": "a", "biped": {}, "colour": "red"}], "actions": [{"task": "door"}]})",
       "found \"colour\""},
      {"unknown_biped_key", R"({"characters": [{"name": "a", "biped": {"heigth": 1.6}}], "actions": [{"task": "door"}]})", "\"heigth\""},
      {"wrong_type", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}], "variants": "3"})", "\"variants\""},
      {"biped_out_of_range", R"({"characters": [{"name": "a", "biped": {"height": 7}}], "actions": [{"task": "door"}]})",
       "characters[0].biped.height"},
      {"variants_out_of_range", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}], "variants": 1001})",
       "\"variants\""},
      {"variants_zero", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}], "variants": 0})", "\"variants\""},
      {"missing_file", R"({"characters": [{"name": "a", "file": "nowhere.bvh"}], "actions": [{"task": "door"}]})",
       "\"characters[0].file\", found \"nowhere.bvh\", which does not exist"},
      {"missing_scene", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door", "scene": "no_room.json"}]})",
       "\"actions[0].scene\""},
      {"bad_task", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "dance"}]})", "one of door, grab, found 'dance'"},
      {"bad_control", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door", "control": "fk7"}]})",
       "expected fk, ik or fk6 for \"actions[0].control\""},
      {"no_task", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"control": "fk"}]})", "\"task\""},
      {"bad_arms", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door", "arms": "left"}]})",
       "expected \"knob\" or \"both\" for \"actions[0].arms\", found \"left\""},
      {"both_arms_ik", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door", "control": "ik", "arms": "both"}]})",
       "expected \"both\" only for the door task with fk or fk6 control"},
      {"duplicate_names", R"({"characters": [{"name": "a", "biped": {}}, {"name": "a", "biped": {}}], "actions": [{"task": "door"}]})",
       "a name no other character has"},
      {"duplicate_actions", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}, {"task": "door"}]})",
       "a name no other action has"},
      {"unsafe_name", R"({"characters": [{"name": "../up", "biped": {}}], "actions": [{"task": "door"}]})", "used as a folder name"},
      {"both_biped_and_file", R"({"characters": [{"name": "a", "biped": {}, "file": "x.bvh"}], "actions": [{"task": "door"}]})",
       "either \"biped\""},
      {"units_on_biped", R"({"characters": [{"name": "a", "biped": {}, "units": "cm"}], "actions": [{"task": "door"}]})",
       "no \"units\" beside \"biped\""},
      {"no_characters", R"({"characters": [], "actions": [{"task": "door"}]})", "at least one character"},
      {"not_json", R"({"characters": [)", "expected"},
      {"bad_seed", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}], "seed": -1})", "\"seed\""},
  };
  const std::string dir = work("bad");
  for (const BadManifest& c : cases) {
    const std::string manifest = dir + "/" + c.name + ".json";
    writeText(manifest, c.text);
    const std::string out = dir + "/" + c.name + "_out";
    const auto r = runKine("batch plan " + manifest + " -o " + out);
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("kine batch: " + manifest + ":", 0), 0u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // A rig that is not a rig: the manifest's key, then the file's own line and column.
  writeText(dir + "/broken.bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
  writeText(dir + "/broken_rig.json", R"({"characters": [{"name": "a", "file": "broken.bvh"}], "actions": [{"task": "door"}]})");
  const auto r = runKine("batch plan " + dir + "/broken_rig.json -o " + dir + "/broken_out");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("broken_rig.json:1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"characters[0].file\": " + dir + "/broken.bvh:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/broken_out"));
}

// kine batch merge copies a glTF rig with the files its JSON names, read through kine's JSON
// reader: a .gltf that glTF readers take but that is not strict JSON (a key twice) is exit 2,
// naming the file, the line and the column, and no library is written.
TEST(BatchCli, MergeNamesARigsJsonAtItsLineAndColumn) {
  const std::string dir = work("merge_hostile_rig");
  const std::string character = std::string(KINE_TEST_DATA) + "/character/";
  fs::copy_file(character + "textured_character.bin", dir + "/textured_character.bin");
  const std::string gltf = slurpFile(character + "textured_character.gltf");
  ASSERT_EQ(gltf[0], '{');
  const auto [text, at] = markedText("{\"extras\": {\"note\": 1},\n@\"extras\": {\"note\": 2},\n" + gltf.substr(1));
  writeText(dir + "/rig.gltf", text);
  writeText(dir + "/manifest.json", "{\"characters\": [{\"name\": \"tex\", \"file\": \"rig.gltf\"}], \"actions\": [{\"task\": \"door\", \"control\": \"fk\"}]}\n");
  const auto plan = runKine("batch plan " + dir + "/manifest.json -o " + dir + "/batch");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const auto r = runKine("batch merge " + dir + "/batch -o " + dir + "/library");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/rig.gltf:" + at + ": expected each key once in an object, found \"extras\" again (first at 1:2)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/library/library.json"));
}

TEST(BatchCli, RunRefusesAMissingPlanABadIndexOrShardBeforeAnyJob) {
  const std::string dir = work("refuse");
  const auto none = runKine("batch run " + dir + "/nothing");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("jobs.json: expected the jobs of a batch, found no such file"), std::string::npos) << none.err;
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  const auto index = runKine("batch run " + dir + " --index 4");
  EXPECT_EQ(index.status, 2);
  EXPECT_NE(index.err.find("--index: expected a job from 0 to 3, got 4"), std::string::npos) << index.err;
  for (const char* shard : {"2/2", "1", "a/b", "-1/2", "0/0"}) {
    const auto r = runKine("batch run " + dir + " --shard " + shard);
    EXPECT_EQ(r.status, 2) << shard;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  }
  EXPECT_EQ(runKine("batch run " + dir + " --shard 0/2 --index 1").status, 2);
  EXPECT_FALSE(fs::exists(dir + "/jobs"));
  // A jobs.json edited by hand (a job's seed changed) is refused, naming the file and key.
  nlohmann::json plan = readJson(dir + "/jobs.json");
  plan["jobs"][1]["seed"] = 5;
  writeText(dir + "/jobs.json", plan.dump(2));
  const auto edited = runKine("batch run " + dir);
  EXPECT_EQ(edited.status, 2);
  EXPECT_NE(edited.err.find(dir + "/jobs.json:"), std::string::npos) << edited.err;
  EXPECT_NE(edited.err.find("rerun kine batch plan"), std::string::npos) << edited.err;
}

TEST(BatchCli, SlurmWritesAnArrayScriptRunningOneJobPerTask) {
  const std::string dir = work("script");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  const auto r = runKine("batch slurm " + dir + " --partition debug --array-max 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("4 jobs as 4 array tasks, at most 2 at once"), std::string::npos) << r.out;
  const std::string script = slurpFile(dir + "/batch.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-3%2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --partition=debug\n"), std::string::npos) << script;
  const std::string kine = fs::canonical(KINE_BINARY).string();
  EXPECT_NE(script.find("exec '" + kine + "' batch run '" + fs::absolute(dir).lexically_normal().string() + "' --index \"$SLURM_ARRAY_TASK_ID\" -j 1"),
            std::string::npos)
      << script;
  EXPECT_TRUE(fs::is_directory(dir + "/slurm"));
  // bash accepts it.
  EXPECT_EQ(kine_test::shell("bash -n " + dir + "/batch.sbatch").status, 0);
}

// A marker vouches for the files its job wrote, not only for the inputs: a truncated, changed or
// missing output makes the job pending again (status says which file and why), merge leaves it
// out (exit 1, or 2 when nothing else is done) and run runs it again.
TEST(BatchCli, AnOutputThatIsNotWhatItsJobWroteMakesTheJobPending) {
  const std::string dir = work("outputs");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  ASSERT_EQ(runKine("batch run " + dir + " -j 2").status, 0);
  const std::string job0 = dir + "/jobs/short/door-fk/v1", job1 = dir + "/jobs/short/door-fk/v2";
  // The marker records each file's size and SHA-256 as it is on disk.
  const nlohmann::json marker = readJson(job0 + "/done.json");
  EXPECT_EQ(marker["version"], 2);
  ASSERT_EQ(marker["outputs"].size(), 3u);
  for (const auto& o : marker["outputs"]) {
    const std::string bytes = slurpFile(job0 + "/" + o["file"].get<std::string>());
    EXPECT_EQ(o["bytes"], bytes.size()) << o;
    EXPECT_EQ(o["sha256"], kine::cli::sha256Hex(bytes)) << o;
  }
  const std::string action = slurpFile(job0 + "/action.json");
  const std::string svg1 = slurpFile(job1 + "/curve.svg");

  // Job 0: action.json cut in half, as a full disk or a kill during a copy leaves it.
  writeText(job0 + "/action.json", action.substr(0, action.size() / 2));
  // Job 1: one byte of its curve.svg changed, the size kept.
  std::string changed = svg1;
  changed[changed.size() / 2] = changed[changed.size() / 2] == 'x' ? 'y' : 'x';
  writeText(job1 + "/curve.svg", changed);
  // Job 2: its curve.csv gone. Job 3: a marker of an older kine, without the outputs' record.
  const std::string job2 = dir + "/jobs/rig/door-fk/v1", job3 = dir + "/jobs/rig/door-fk/v2";
  fs::remove(job2 + "/curve.csv");
  nlohmann::json old = readJson(job3 + "/done.json");
  old.erase("outputs");
  old["version"] = 1;
  writeText(job3 + "/done.json", old.dump(2));

  const auto st = runKine("batch status " + dir + " --json");
  ASSERT_EQ(st.status, 0) << st.err;
  const nlohmann::json status = nlohmann::json::parse(st.out);
  EXPECT_EQ(status["done"], 0);
  EXPECT_EQ(status["pending"], 4);
  ASSERT_EQ(status["pending_jobs"].size(), 4u);
  const std::string why[] = {
      "jobs/short/door-fk/v1/action.json is " + std::to_string(action.size() / 2) + " bytes, its marker says " + std::to_string(action.size()),
      "jobs/short/door-fk/v2/curve.svg has changed since the job ran",
      "jobs/rig/door-fk/v1/curve.csv is missing",
      "jobs/rig/door-fk/v2/done.json records no output sizes and hashes",
  };
  for (std::size_t k = 0; k < 4; ++k) {
    const nlohmann::json& p = status["pending_jobs"][k];
    EXPECT_TRUE(p["outputs_changed"].get<bool>()) << p;
    EXPECT_FALSE(p["inputs_changed"].get<bool>()) << p;
    EXPECT_NE(p["outputs_problem"].get<std::string>().find(why[k]), std::string::npos) << p;
  }
  const auto text = runKine("batch status " + dir);
  EXPECT_NE(text.out.find("pending: job 0 short/door-fk/v1 (" + why[0]), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("4 of them with outputs that are not what their job wrote"), std::string::npos) << text.out;

  // Nothing done: merge writes nothing and exits 2.
  const auto none = runKine("batch merge " + dir + " -o " + dir + "/library");
  EXPECT_EQ(none.status, 2) << none.err;
  EXPECT_FALSE(fs::exists(dir + "/library"));

  // Run again: the four run again (said on stderr, with the reason), and are done after.
  const auto rerun = runKine("batch run " + dir + " --index 0 --json");
  ASSERT_EQ(rerun.status, 0) << rerun.err;
  EXPECT_EQ(nlohmann::json::parse(rerun.out)["ran"], 1);
  EXPECT_NE(rerun.err.find("kine batch run: job 0 short/door-fk/v1 runs again: " + why[0]), std::string::npos) << rerun.err;
  EXPECT_EQ(slurpFile(job0 + "/action.json"), action);  // learning is deterministic

  // One done, three not: merge takes the one, leaves the others out naming why, exit 1.
  const auto partial = runKine("batch merge " + dir + " -o " + dir + "/library");
  EXPECT_EQ(partial.status, 1) << partial.err;
  EXPECT_NE(partial.err.find("left out job 1 short/door-fk/v2: pending (" + why[1]), std::string::npos) << partial.err;
  const nlohmann::json index = readJson(dir + "/library/library.json");
  ASSERT_EQ(index["entries"].size(), 1u);
  EXPECT_EQ(slurpFile(dir + "/library/" + index["entries"][0]["file"].get<std::string>()), action);
  ASSERT_EQ(index["left_out"].size(), 3u);
  EXPECT_NE(index["left_out"][0]["outputs_problem"].get<std::string>().find(why[1]), std::string::npos) << index["left_out"];
  EXPECT_FALSE(fs::exists(dir + "/library/short/door-fk/v2.json"));

  const auto all = runKine("batch run " + dir + " --json");
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_EQ(nlohmann::json::parse(all.out)["ran"], 3);
  EXPECT_EQ(slurpFile(job1 + "/curve.svg"), svg1);
  EXPECT_EQ(nlohmann::json::parse(runKine("batch status " + dir + " --json").out)["done"], 4);
  EXPECT_EQ(runKine("batch merge " + dir + " -o " + dir + "/library").status, 0);
}

// Names become folders, and a file system that ignores case (macOS's, Windows') makes one
// folder of "Tall" and "tall": such names are refused at plan time, both named, with positions.
TEST(BatchCli, NamesEqualButForCaseAreRefused) {
  const std::string dir = work("case");
  struct Case {
    const char* name;
    const char* text;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"characters", "{\"characters\": [{\"name\": \"tall\", \"biped\": {}},\n {\"name\": \"Tall\", \"biped\": {}}], \"actions\": [{\"task\": \"door\"}]}",
       {"case_characters.json:2:11: expected a name no other character has, case aside", "found \"Tall\" and \"tall\"",
        "characters[0].name at " + dir + "/case_characters.json:1:26"}},
      {"actions", "{\"characters\": [{\"name\": \"a\", \"biped\": {}}], \"actions\": [{\"task\": \"door\"},\n {\"task\": \"door\", \"name\": \"Door-FK\"}]}",
       {"case_actions.json:2:27: expected a name no other action has, case aside", "found \"Door-FK\" and \"door-fk\"",
        "actions[0] at " + dir + "/case_actions.json:1:"}},
  };
  for (const Case& c : cases) {
    const std::string manifest = dir + "/case_" + c.name + ".json";
    writeText(manifest, c.text);
    const auto r = runKine("batch plan " + manifest + " -o " + dir + "/out_" + c.name);
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("kine batch: " + dir + "/", 0), 0u) << r.err;
    for (const std::string& e : c.expected) EXPECT_NE(r.err.find(e), std::string::npos) << c.name << ": " << e << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out_" + c.name)) << c.name;
  }
  // jobs.json is read by the same reader: one edited to such names is refused too.
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir + "/plan").status, 0);
  nlohmann::json plan = readJson(dir + "/plan/jobs.json");
  plan["characters"][1]["name"] = "SHORT";
  writeText(dir + "/plan/jobs.json", plan.dump(2));
  const auto edited = runKine("batch run " + dir + "/plan");
  EXPECT_EQ(edited.status, 2) << edited.err;
  EXPECT_NE(edited.err.find("found \"SHORT\" and \"short\""), std::string::npos) << edited.err;
  EXPECT_FALSE(fs::exists(dir + "/plan/jobs"));
}

// Another kine started in the background: its pid, and its exit status once it ends.
struct Background {
  pid_t pid = -1;
  std::string out, err;
};

Background startKine(const std::string& args, const std::string& stem) {
  Background b{-1, stem + ".out", stem + ".err"};
  const std::string command = "exec " + std::string(KINE_BINARY) + " " + args + " >" + b.out + " 2>" + b.err;
  b.pid = ::fork();
  if (b.pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return b;
}

int waitFor(const Background& b) {
  int raw = 0;
  if (::waitpid(b.pid, &raw, 0) != b.pid) return -2;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? 128 + WTERMSIG(raw) : -1;
}

// Polls until `ready` (a safety deadline of minutes, not a timing: nothing is measured).
bool eventually(const std::function<bool()>& ready) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

bool running(pid_t pid) {
  int raw = 0;
  return ::waitpid(pid, &raw, WNOHANG) == 0;
}

// A batch of many jobs, so that a run of it stays busy until the test kills it.
std::string longBatch(const std::string& dir) {
  writeText(dir + "/many.json", R"({"characters": [{"name": "a", "biped": {}}], "actions": [{"task": "door"}], "variants": 1000})");
  EXPECT_EQ(runKine("batch plan " + dir + "/many.json -o " + dir + "/b").status, 0);
  return dir + "/b";
}

// Waits until the run `b` holds the folder's lock (its pid written there).
void waitForTheLock(const std::string& batch, const Background& b) {
  ASSERT_TRUE(eventually([&] { return slurpFile(batch + "/batch.lock") == std::to_string(b.pid) + "\n" || !running(b.pid); }))
      << slurpFile(b.err);
  ASSERT_TRUE(running(b.pid)) << "the first run ended early: " << slurpFile(b.out) << slurpFile(b.err);
}

TEST(BatchConcurrency, ASecondRunOrAMergeOfABusyFolderIsRefusedNamingTheLockAndItsHolder) {
  const std::string dir = work("busy");
  const std::string batch = longBatch(dir);
  const std::string jobs = slurpFile(batch + "/jobs.json");
  const Background first = startKine("batch run " + batch + " -j 1", dir + "/first");
  waitForTheLock(batch, first);
  const std::string held = "kine batch: " + batch + "/batch.lock: held by pid " + std::to_string(first.pid) + ": ";
  for (const std::string& second : {"batch run " + batch, "batch run " + batch + " --index 999", "batch run " + batch + " --shard 1/2"}) {
    const auto r = runKine(second);
    EXPECT_EQ(r.status, 1) << second << ": " << r.err;
    EXPECT_EQ(r.err.rfind(held + "another kine batch command is using " + batch + "; nothing was run", 0), 0u) << second << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "") << second;
  }
  const auto merge = runKine("batch merge " + batch + " -o " + dir + "/library");
  EXPECT_EQ(merge.status, 1) << merge.err;
  EXPECT_EQ(merge.err.rfind(held + "a kine batch run is using " + batch + "; nothing was merged", 0), 0u) << merge.err;
  EXPECT_FALSE(fs::exists(dir + "/library"));
  const auto plan = runKine("batch plan " + dir + "/many.json -o " + batch);
  EXPECT_EQ(plan.status, 1) << plan.err;
  EXPECT_EQ(plan.err.rfind(held, 0), 0u) << plan.err;
  EXPECT_EQ(slurpFile(batch + "/jobs.json"), jobs);
  // Status only reads: it answers while the run goes on.
  EXPECT_EQ(runKine("batch status " + batch + " --json").status, 0);

  // Killed, the holder leaves its pid in the file, and that locks nothing.
  ASSERT_EQ(::kill(first.pid, SIGKILL), 0);
  EXPECT_EQ(waitFor(first), 128 + SIGKILL);
  EXPECT_EQ(slurpFile(batch + "/batch.lock"), std::to_string(first.pid) + "\n");
  const auto after = runKine("batch run " + batch + " --index 0 --json");
  EXPECT_EQ(after.status, 0) << after.err;
  const auto merged = runKine("batch merge " + batch + " -o " + dir + "/library");
  EXPECT_EQ(merged.status, 1) << merged.err;  // one job done, the rest pending
  EXPECT_TRUE(fs::exists(dir + "/library/library.json"));
}

// Shards and single jobs (Slurm's array tasks) run side by side; a merge waits for them all.
TEST(BatchConcurrency, ShardsRunSideBySideAndAMergeIsRefusedWhileAnyRuns) {
  const std::string dir = work("shards");
  const std::string batch = longBatch(dir);
  const Background shard = startKine("batch run " + batch + " --shard 0/2 -j 1", dir + "/shard");
  waitForTheLock(batch, shard);
  const auto odd = runKine("batch run " + batch + " --index 1 --json");
  ASSERT_EQ(odd.status, 0) << odd.err;
  EXPECT_EQ(nlohmann::json::parse(odd.out)["ran"], 1);
  // The lock's text now names the run that ended last; the message names the one that holds it.
  const auto merge = runKine("batch merge " + batch + " -o " + dir + "/library");
  EXPECT_EQ(merge.status, 1) << merge.err;
  EXPECT_NE(merge.err.find("batch.lock: held by pid " + std::to_string(shard.pid) + ": "), std::string::npos) << merge.err;
  EXPECT_FALSE(fs::exists(dir + "/library"));
  const auto whole = runKine("batch run " + batch);
  EXPECT_EQ(whole.status, 1) << whole.err;
  ASSERT_EQ(::kill(shard.pid, SIGKILL), 0);
  waitFor(shard);
}

// Two runs that both take one job: the second waits for the first's job lock, and then takes
// the first's result rather than running the job again. Here the test holds the job's lock.
TEST(BatchConcurrency, ARunWaitsForAJobAnotherRunHoldsAndTakesItsResult) {
  const std::string dir = work("job_lock");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir + "/b").status, 0);
  const std::string job = dir + "/b/jobs/short/door-fk/v1";
  fs::create_directories(job);
  const int fd = ::open((job + "/job.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const Background waiting = startKine("batch run " + dir + "/b --index 0 --json", dir + "/waiting");
  const std::string said = "kine batch run: job 0 short/door-fk/v1 is being run by pid " + std::to_string(::getpid()) + " (" + job +
                           "/job.lock); waiting for it\n";
  ASSERT_TRUE(eventually([&] { return slurpFile(waiting.err).find(said) != std::string::npos || !running(waiting.pid); }))
      << slurpFile(waiting.err);
  ASSERT_TRUE(running(waiting.pid)) << slurpFile(waiting.err);
  EXPECT_FALSE(fs::exists(job + "/done.json"));  // it waits, and has not started the job
  ::close(fd);  // the "other run" ends without finishing the job
  EXPECT_EQ(waitFor(waiting), 0) << slurpFile(waiting.err);
  EXPECT_EQ(nlohmann::json::parse(slurpFile(waiting.out))["ran"], 1);
  EXPECT_TRUE(fs::exists(job + "/done.json"));

  // Held again, by a run that finishes the job meanwhile: the waiting run takes its result.
  const std::string marker = slurpFile(job + "/done.json");
  const int again = ::open((job + "/job.lock").c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(again, 0);
  ASSERT_EQ(::flock(again, LOCK_EX), 0);
  fs::rename(job + "/done.json", dir + "/done.json.aside");  // "running": not done
  const Background second = startKine("batch run " + dir + "/b --index 0 --json", dir + "/second");
  ASSERT_TRUE(eventually([&] { return slurpFile(second.err).find(said) != std::string::npos || !running(second.pid); }))
      << slurpFile(second.err);
  fs::rename(dir + "/done.json.aside", job + "/done.json");  // "finished"
  ::close(again);
  EXPECT_EQ(waitFor(second), 0) << slurpFile(second.err);
  const nlohmann::json s = nlohmann::json::parse(slurpFile(second.out));
  EXPECT_EQ(s["skipped"], 1);
  EXPECT_EQ(s["solved"], 1);
  EXPECT_EQ(slurpFile(job + "/done.json"), marker);
}

// The real thing: a single-node Slurm started here, the array submitted with sbatch, waited
// for, and every output checked.
TEST(BatchSlurm, AJobArrayOnARealSlurmClusterRunsEveryJob) {
  kine_test::SlurmCluster cluster;
  if (!cluster.error().empty()) GTEST_SKIP() << "a single-node Slurm could not start here: " << cluster.error();
  const std::string dir = work("slurm");
  ASSERT_EQ(runKine("batch plan " + kData + "small.json -o " + dir).status, 0);
  ASSERT_EQ(runKine("batch slurm " + dir + " --array-max 2").status, 0);
  const auto submitted = kine_test::shell("sbatch --parsable " + dir + "/batch.sbatch");
  ASSERT_EQ(submitted.status, 0) << submitted.out << cluster.logs();
  const std::string id = submitted.out.substr(0, submitted.out.find_first_of(";\n"));
  ASSERT_FALSE(id.empty());
  // Generous: four jobs of well under a second each, but a fresh controller schedules slowly.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  bool finished = false;
  while (std::chrono::steady_clock::now() < end) {
    const auto q = kine_test::shell("squeue -h -j " + id + " -o %T");
    if (q.status == 0 && q.out.find_first_not_of(" \n") == std::string::npos) {
      finished = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  ASSERT_TRUE(finished) << "the array did not finish within 300 s: " << kine_test::shell("squeue").out << cluster.logs();
  // Each array task completed with exit code 0 (the controller keeps finished jobs for MinJobAge).
  const auto jobs = kine_test::shell("scontrol -o show job " + id);
  int completed = 0;
  std::stringstream lines(jobs.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("ArrayTaskId=") == std::string::npos) continue;
    EXPECT_NE(line.find("JobState=COMPLETED"), std::string::npos) << line;
    EXPECT_NE(line.find("ExitCode=0:0"), std::string::npos) << line;
    ++completed;
  }
  EXPECT_EQ(completed, 4) << jobs.out;
  for (int task = 0; task < 4; ++task) {
    const std::string log = slurpFile(dir + "/slurm/" + id + "_" + std::to_string(task) + ".out");
    EXPECT_NE(log.find("kine batch run: 1 of 4 jobs in"), std::string::npos) << "task " << task << ": " << log;
    EXPECT_NE(log.find("1 solved, 0 failed"), std::string::npos) << "task " << task << ": " << log;
  }
  const nlohmann::json status = nlohmann::json::parse(runKine("batch status " + dir + " --json").out);
  EXPECT_EQ(status["done"], 4);
  EXPECT_EQ(status["failed"], 0);
  EXPECT_EQ(status["pending"], 0);
  const nlohmann::json plan = readJson(dir + "/jobs.json");
  for (const auto& job : plan["jobs"]) {
    const std::string out = dir + "/" + job["out"].get<std::string>();
    EXPECT_TRUE(readJson(out + "/action.json")["solved"].get<bool>()) << out;
    EXPECT_EQ(readJson(out + "/action.json")["seed"], job["seed"]) << out;
    EXPECT_EQ(readJson(out + "/done.json")["result"], "solved") << out;
  }
}

}  // namespace
