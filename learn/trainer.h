// The training loop: epochs of exploration and Q updates until the greedy rollout from the
// start reaches the goal with an unchanged length for `stable_epochs` epochs in a row, or
// until max_epochs. Also the greedy rollout, a breadth-first shortest solution (the oracle
// the tests compare with) and re-simulation of a solution from scratch.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "learn/task.h"
#include "learn/exploration.h"
#include "learn/q_table.h"

namespace kine::learn {

struct TrainingProgress {
  int epoch = 0;
  std::size_t states_visited = 0;
  int best_length = -1;  // current greedy solution length, -1 if none
  double elapsed_seconds = 0.0;
};

// Upper limits of the counts below: past them a run would take days or allocate without
// bound, so they are errors rather than silent hours of work.
inline constexpr int kMaxEpochs = 100'000'000;
inline constexpr int kMaxStepCap = 1'000'000;
inline constexpr int kMaxVariants = 1000;

struct TrainingOptions {
  int max_epochs = 20000;        // 1 to kMaxEpochs
  int step_cap = 200;            // low-level actions per epoch before it is cut off, 1 to kMaxStepCap
  float gamma = 0.95f;           // discount (paper: 0.95), [0, 1)
  float alpha = 1.0f;            // (0, 1]; 1: the deterministic update; < 1: the stochastic one
  EpsilonGreedy exploration;     // start and end in [0, 1], decay_epochs > 0
  int random_start_epochs = -1;  // epochs started in random states, 0 to kMaxEpochs; -1: 500 for fk6, else 0
  int stable_epochs = 20;        // solved once the greedy length is unchanged this long, 1 to kMaxEpochs
  int average_window = 20;       // moving average of actions per epoch, for the curve, 1 to 10^6
  std::uint64_t seed = 1;        // any value
  TableKind table = TableKind::kAuto;  // the Q table's storage; every kind learns the same values
  std::function<void(const TrainingProgress&)> progress;  // called after every epoch, if set (the caller limits redraws)
};
// Throws std::invalid_argument naming the option when out of range.
void validate(const TrainingOptions& options);
// The options with every "per control" default made a value (random_start_epochs -1: 500 for
// fk6, whose 2 million states a start from one place explores too slowly, else 0); the one
// place that default lives. Training, action.json and the CLI all take it from here.
TrainingOptions resolved(const TrainingOptions& options, Control control);
TrainingOptions resolved(const TrainingOptions& options, const Task& task);

// The learning curve keeps at most this many points: a long run keeps every 2nd, 4th, ...
// epoch (the last epoch always), so its memory stays bounded (about 4 MB) however many
// epochs it runs.
inline constexpr std::size_t kMaxCurvePoints = 100'000;

struct CurvePoint {
  int epoch = 0;
  int actions = 0;              // low-level actions in this epoch
  double average = 0.0;         // moving average over average_window epochs
  int greedy_length = -1;       // greedy solution length after this epoch, -1 if none
  double elapsed_seconds = 0.0;
};

// A sequence of actions from the start and the states it passes through.
struct Solution {
  std::vector<int> actions;
  std::vector<StateIndex> states;      // actions.size() + 1 states, the start first
  std::vector<unsigned char> event;  // per state: the task's event has happened (the door open, the cup held)
  bool reaches_goal = false;
};

struct TrainingResult {
  std::uint64_t seed = 0;       // the seed this run used
  bool solved = false;
  int epochs_to_solution = -1;  // first epoch of the stable run
  int epochs_run = 0;
  int solution_length = -1;
  double wall_seconds = 0.0;
  std::vector<CurvePoint> curve;  // every epoch, or evenly thinned past kMaxCurvePoints; the last epoch's point last
  Solution solution;            // the greedy solution (or the best attempt when unsolved)
  std::uint64_t q_hash = 0;
  std::size_t states_visited = 0;  // distinct (state, door) pairs the task evaluated
  std::size_t q_bytes = 0;
  bool q_sparse = false;        // the table was sparse
  std::size_t q_rows = 0;       // states with a row (sparse), or every state
  std::size_t memo_bytes = 0;   // the task's memos of what each state is (dense or sparse)
  bool memo_sparse = false;     // the memos were sparse (a space past kDenseMemoMaxIndices)
};

TrainingResult train(const Task& task, const TrainingOptions& options);

// Follows the greedy policy (lowest-index ties) from the start for at most step_cap steps.
Solution greedyRollout(const Task& task, TaskData& data, const QTable& q, int step_cap);
// The same into `out`, reusing its storage.
void greedyRollout(const Task& task, TaskData& data, const QTable& q, int step_cap, Solution& out);

// The breadth-first search's answer: a shortest solution, none within max_length, or unknown
// (the search met its node budget first).
enum class SearchResult { kFound, kNone, kUnknown };
struct ShortestSearch {
  SearchResult result = SearchResult::kNone;
  Solution solution;      // when found
  std::size_t nodes = 0;  // (state, event) pairs reached
};
// Spaces of up to kDenseSearchMaxNodes (state, event) pairs (fk, ik, fk6: 4.2 million) are
// searched whole in dense arrays; larger ones (two arms: fk 44 million pairs, fk6 about 10^12)
// in a hash map until kShortestNodeBudget pairs have been reached, then the answer is unknown.
inline constexpr StateIndex kDenseSearchMaxNodes = StateIndex{1} << 23;
inline constexpr std::size_t kShortestNodeBudget = 2'000'000;

// The shortest solution by breadth-first search over (state, event); max_nodes: the budget
// of a large space (1 or more; std::invalid_argument otherwise).
ShortestSearch searchShortest(const Task& task, int max_length = 64, std::size_t max_nodes = kShortestNodeBudget);
// Its solution: empty with reaches_goal false if none within max_length (or unknown).
Solution shortestSolution(const Task& task, int max_length = 64);

// Re-simulates `actions` from the start with fresh data and no memo, checking every state:
// true when it ends at the goal with no illegal move before; else `why` says what happened.
// The event action is checked to be taken where it can be.
bool validateSolution(const Task& task, const std::vector<int>& actions, std::string* why = nullptr);

// Levenshtein distance between two action sequences.
int editDistance(const std::vector<int>& a, const std::vector<int>& b);

// K distinct valid solutions from seeds seed, seed + 1, ... (at most 8 K runs), K from 1 to
// kMaxVariants (std::invalid_argument otherwise). Each is
// validated by re-simulation. Results in the order found; fewer than K if no more distinct
// solutions turned up.
std::vector<TrainingResult> learnVariants(const Task& task, const TrainingOptions& options, int variants);

}  // namespace kine::learn
