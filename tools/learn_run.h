// The learning job shared by `kine learn` and `kine demo`: train (with variants), write
// action.json (+ action-2.json ...), curve.csv and curve.svg into a folder, print a summary.
#pragma once

#include <string>
#include <vector>

#include "kine/biped.h"
#include "kine/scene.h"
#include "learn/body_grid.h"
#include "learn/door_scene.h"
#include "learn/door_task.h"
#include "learn/grab_task.h"
#include "learn/trainer.h"

namespace kine::cli {

struct LearnJob {
  BipedOptions character;
  learn::DoorSceneOptions scene;
  learn::TaskOptions task;          // task.kind: the door or grab
  learn::TrainingOptions training;
  int variants = 1;                 // 1 to learn::kMaxVariants
  std::string out = "out";
  std::vector<std::string> inputs;  // files the job was read from: never written over
  std::string scene_file;           // where job.scene was read from, for messages; empty: built in
  // The door task's grid values the user set (a scene file's wall_distance); the others follow
  // the body (learn::followBody) and action.json records what was learned on.
  learn::GridGiven grid_given;
  bool json = false;
  std::string label = "kine learn";  // how the summary and messages start
  // No progress line, summary or messages: the caller reports (kine batch, which runs jobs on
  // several threads at once; a quiet job touches no shared state).
  bool quiet = false;
};

// Returns the exit status: 0 solved, 1 not solved (files still written, marked unsolved) or
// unsolvable (the breadth-first search finds no way; nothing written).
// Throws std::invalid_argument for bad options and std::runtime_error for unwritable output
// (the caller maps both to exit 2).
int runLearnJob(const LearnJob& job);

// The files runLearnJob writes into job.out.
std::vector<std::string> learnOutputFiles(const LearnJob& job);

// Creates the folder if needed and checks that a file can be written there; throws
// std::runtime_error("cannot write to DIR: reason") otherwise. Returns the folders it made,
// outermost first (none when `dir` was there), listed to be removed on Ctrl-C if empty
// (formats/interrupt_cleanup.h) until an OutputsMade given them keeps them.
std::vector<std::string> prepareOutputFolder(const std::string& dir);

// What a command made, taken back unless it finishes: files it created (not those it
// replaced, which hold complete new bytes) and then the folders it made, if empty. A learn
// that fails on a full disk, or is interrupted by Ctrl-C (formats/interrupt_cleanup.h),
// leaves nothing behind.
class OutputsMade {
 public:
  OutputsMade() = default;
  OutputsMade(const OutputsMade&) = delete;
  OutputsMade& operator=(const OutputsMade&) = delete;
  ~OutputsMade();
  // Folders from prepareOutputFolder (already listed for an interrupt).
  void folders(std::vector<std::string> made);
  // Call before writing `path`: it is removed on failure if it did not exist before.
  void file(const std::string& path);
  // Every output complete: nothing is taken back, on failure or on Ctrl-C.
  void keep();
  // Nothing taken back by this object, but the paths stay listed for an interrupt (a caller
  // takes them over).
  void handOver() { keep_ = true; }

 private:
  void unlist();
  std::vector<std::string> folders_, files_;
  bool keep_ = false;
};

// Prints "LABEL: epoch N of LIMIT, states visited V, best L, T s, at most E left" on one
// self-overwriting stderr line (tools/progress_line.h: at most 10 redraws a second) when
// stderr is a terminal; nothing otherwise.
learn::TrainingOptions withProgress(learn::TrainingOptions options, const std::string& label);
void endProgress();

}  // namespace kine::cli
