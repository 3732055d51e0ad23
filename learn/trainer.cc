#include "learn/trainer.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <stdexcept>
#include <unordered_map>

namespace kine::learn {

void validate(const TrainingOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  auto count = [&](const char* name, int value, int min, int max) {
    if (value < min || value > max) {
      fail(std::string(name) + ": expected an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got " +
           std::to_string(value));
    }
  };
  count("epochs", o.max_epochs, 1, kMaxEpochs);
  count("step_cap", o.step_cap, 1, kMaxStepCap);
  if (!(o.gamma >= 0.0f && o.gamma < 1.0f)) fail("gamma: expected [0, 1), got " + std::to_string(o.gamma));
  if (!(o.alpha > 0.0f && o.alpha <= 1.0f)) fail("alpha: expected (0, 1], got " + std::to_string(o.alpha));
  if (!(o.exploration.start >= 0.0 && o.exploration.start <= 1.0 && o.exploration.end >= 0.0 && o.exploration.end <= 1.0)) {
    fail("epsilon: expected values in [0, 1], got " + std::to_string(o.exploration.start) + " to " + std::to_string(o.exploration.end));
  }
  if (!(o.exploration.decay_epochs > 0.0)) {
    fail("epsilon decay: expected a positive number of epochs, got " + std::to_string(o.exploration.decay_epochs));
  }
  count("random_starts", o.random_start_epochs, -1, kMaxEpochs);
  count("stable_epochs", o.stable_epochs, 1, kMaxEpochs);
  count("average_window", o.average_window, 1, 1'000'000);  // a ring of this many ints
}

TrainingOptions resolved(const TrainingOptions& options, Control control) {
  TrainingOptions r = options;
  if (r.random_start_epochs < 0) r.random_start_epochs = control == Control::kFk6 ? 500 : 0;
  return r;
}

TrainingOptions resolved(const TrainingOptions& options, const Task& task) { return resolved(options, task.options().control); }

void greedyRollout(const Task& task, TaskData& data, const QTable& q, int stepCap, Solution& sol) {
  sol.actions.clear();
  sol.states.clear();
  sol.event.clear();
  sol.reaches_goal = false;
  StateIndex s = reset(task, data, task.startState());
  sol.states.push_back(s);
  sol.event.push_back(0);
  for (int k = 0; k < stepCap; ++k) {
    const int a = greedyAction(q, s, nullptr);
    const StepResult r = step(task, data, s, a);
    // A move past a joint's range is a state of the table, not a pose: it is not played, so
    // a best attempt ends on the last pose it reached (and its file reads back).
    if (r.outcome == Outcome::kForbidden) break;
    sol.actions.push_back(a);
    sol.states.push_back(r.next);
    sol.event.push_back(data.event ? 1 : 0);
    s = r.next;
    if (r.terminal) {
      sol.reaches_goal = r.outcome == Outcome::kGoal;
      break;
    }
  }
}

Solution greedyRollout(const Task& task, TaskData& data, const QTable& q, int stepCap) {
  Solution sol;
  greedyRollout(task, data, q, stepCap, sol);
  return sol;
}

TrainingResult train(const Task& task, const TrainingOptions& options) {
  validate(options);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point begin = Clock::now();
  TrainingResult result;
  result.seed = options.seed;
  QTable q(task.stateCount(), task.actionCount(), 0.0f, options.table);
  TaskData data(task);
  std::mt19937_64 rng(options.seed);
  const int randomStarts = resolved(options, task).random_start_epochs;
  // The moving average's window as a ring; the greedy rollout's buffers are reused, so an
  // epoch allocates nothing once they have grown.
  std::vector<int> window(options.average_window, 0);
  int windowFill = 0;
  long windowSum = 0;
  Solution greedy;
  int stableLength = -1, stableSince = -1;
  result.curve.reserve(std::min<std::size_t>(static_cast<std::size_t>(options.max_epochs), kMaxCurvePoints));
  int curveStride = 1;  // epochs between the curve's points, doubled each time it fills
  CurvePoint lastPoint;
  for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
    const double epsilon = options.exploration.at(epoch - 1);
    StateIndex s = reset(task, data, epoch <= randomStarts ? randomStartState(task, data, rng) : task.startState());
    int actions = 0;
    for (; actions < options.step_cap;) {
      const int a = selectAction(q, s, epsilon, rng);
      const StepResult r = step(task, data, s, a);
      updateQ(q, s, a, r.reward, r.next, r.terminal, options.gamma, options.alpha);
      ++actions;
      s = r.next;
      if (r.terminal) break;
    }
    int& slot = window[(epoch - 1) % options.average_window];
    windowSum += actions - slot;
    slot = actions;
    windowFill = std::min(windowFill + 1, options.average_window);
    greedyRollout(task, data, q, options.step_cap, greedy);
    const int greedyLength = greedy.reaches_goal ? static_cast<int>(greedy.actions.size()) : -1;
    const double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
    lastPoint = {epoch, actions, static_cast<double>(windowSum) / static_cast<double>(windowFill), greedyLength, elapsed};
    if (epoch % curveStride == 0) {
      if (result.curve.size() == kMaxCurvePoints) {
        // Thinned in place (no allocation): every other point goes, the stride doubles.
        curveStride *= 2;
        const int stride = curveStride;
        result.curve.erase(std::remove_if(result.curve.begin(), result.curve.end(), [stride](const CurvePoint& p) { return p.epoch % stride != 0; }),
                           result.curve.end());
      }
      if (epoch % curveStride == 0) result.curve.push_back(lastPoint);
    }
    result.epochs_run = epoch;
    if (greedyLength > 0 && greedyLength == stableLength) {
      if (epoch - stableSince + 1 >= options.stable_epochs) {
        result.solution = greedy;
        result.solved = true;
        result.epochs_to_solution = stableSince;
        break;
      }
    } else {
      stableLength = greedyLength;
      stableSince = epoch;
    }
    if (options.progress) options.progress({epoch, data.evaluations, greedyLength, elapsed});
  }
  if (result.epochs_run > 0 && (result.curve.empty() || result.curve.back().epoch != result.epochs_run)) {
    if (result.curve.size() == kMaxCurvePoints) result.curve.back() = lastPoint;  // never past the bound
    else result.curve.push_back(lastPoint);
  }
  if (!result.solved) result.solution = greedy;
  result.solution_length = result.solution.reaches_goal ? static_cast<int>(result.solution.actions.size()) : -1;
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  result.q_hash = q.hash();
  result.q_bytes = q.bytes();
  result.q_sparse = q.sparse();
  result.q_rows = q.rowCount();
  result.states_visited = data.evaluations;  // each (state, door) is evaluated once, then memoised
  result.memo_bytes = data.memo.bytes() + data.move_memo.bytes();
  result.memo_sparse = data.memo.sparse();
  return result;
}

namespace {
// Where the search has been: per (state, event) node its parent (-1: the start), the action
// that led there and its depth. Dense arrays for a small space (as fast as ever); a hash map
// of the nodes reached for a larger one.
static_assert(kDenseSearchMaxNodes < (StateIndex{1} << 31), "dense search nodes are 32-bit");
class SearchNodes {
 public:
  explicit SearchNodes(StateIndex nodes) : dense_(nodes <= kDenseSearchMaxNodes) {
    if (dense_) {
      parent_.assign(static_cast<std::size_t>(nodes), -2);
      via_.assign(static_cast<std::size_t>(nodes), -1);
      depth_.assign(static_cast<std::size_t>(nodes), 0);
    }
  }
  bool reached(StateIndex node) const { return dense_ ? parent_[static_cast<std::size_t>(node)] != -2 : map_.count(node) != 0; }
  void add(StateIndex node, StateIndex parent, int via, int depth) {
    ++count_;
    if (!dense_) {
      map_.emplace(node, Entry{parent, via, depth});
      return;
    }
    parent_[static_cast<std::size_t>(node)] = static_cast<std::int32_t>(parent);
    via_[static_cast<std::size_t>(node)] = via;
    depth_[static_cast<std::size_t>(node)] = depth;
  }
  StateIndex parent(StateIndex node) const { return dense_ ? parent_[static_cast<std::size_t>(node)] : map_.at(node).parent; }
  int via(StateIndex node) const { return dense_ ? via_[static_cast<std::size_t>(node)] : map_.at(node).via; }
  int depth(StateIndex node) const { return dense_ ? depth_[static_cast<std::size_t>(node)] : map_.at(node).depth; }
  bool dense() const { return dense_; }
  std::size_t count() const { return count_; }

 private:
  struct Entry {
    StateIndex parent;
    int via, depth;
  };
  bool dense_;
  std::vector<std::int32_t> parent_;  // dense: at most kDenseSearchMaxNodes nodes, 32 bits as ever
  std::vector<int> via_, depth_;
  std::unordered_map<StateIndex, Entry> map_;
  std::size_t count_ = 0;
};
}  // namespace

ShortestSearch searchShortest(const Task& task, int maxLength, std::size_t maxNodes) {
  if (maxNodes < 1) throw std::invalid_argument("shortest search: expected a node budget of 1 or more, got 0");
  TaskData data(task);
  const StateIndex n = task.stateCount();
  // Node = state + event * n; parent links rebuild the path.
  SearchNodes nodes(2 * n);
  std::deque<StateIndex> queue;
  const StateIndex start = reset(task, data, task.startState());
  nodes.add(start, -1, -1, 0);
  queue.push_back(start);
  ShortestSearch search;
  StateIndex goalNode = -1, goalParent = -1;
  int goalAction = -1;
  bool outOfBudget = false;
  while (!queue.empty() && goalNode < 0 && !outOfBudget) {
    const StateIndex node = queue.front();
    queue.pop_front();
    const int depth = nodes.depth(node);
    if (depth >= maxLength) continue;
    const StateIndex s = node % n;
    const bool door = node >= n;
    for (int a = 0; a < task.actionCount() && goalNode < 0; ++a) {
      data.event = door;
      const StepResult r = step(task, data, s, a);
      if (r.terminal) {
        if (r.outcome == Outcome::kGoal) {
          goalNode = r.next + (data.event ? n : 0);
          goalParent = node;
          goalAction = a;
        }
        continue;
      }
      const StateIndex next = r.next + (data.event ? n : 0);
      if (nodes.reached(next)) continue;
      if (!nodes.dense() && nodes.count() >= maxNodes) {
        outOfBudget = true;
        break;
      }
      nodes.add(next, node, a, depth + 1);
      queue.push_back(next);
    }
  }
  search.nodes = nodes.count();
  if (goalNode < 0) {
    search.result = outOfBudget ? SearchResult::kUnknown : SearchResult::kNone;
    return search;
  }
  std::vector<StateIndex> path{goalNode};
  std::vector<int> actions{goalAction};
  for (StateIndex v = goalParent; v >= 0; v = nodes.parent(v)) {
    path.push_back(v);
    if (nodes.parent(v) >= 0) actions.push_back(nodes.via(v));
  }
  std::reverse(path.begin(), path.end());
  std::reverse(actions.begin(), actions.end());
  Solution& sol = search.solution;
  sol.actions = actions;
  for (StateIndex v : path) {
    sol.states.push_back(v % n);
    sol.event.push_back(v >= n ? 1 : 0);
  }
  sol.reaches_goal = true;
  search.result = SearchResult::kFound;
  return search;
}

Solution shortestSolution(const Task& task, int maxLength) { return searchShortest(task, maxLength).solution; }

bool validateSolution(const Task& task, const std::vector<int>& actions, std::string* why) {
  TaskData data(task);
  const StateSpace& space = task.space();
  StateIndex s = reset(task, data, task.startState());
  bool event = false;
  auto say = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (evaluateState(task, data, s, false) == Outcome::kCollision) return say("the start state collides");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    if (actions[k] < 0 || actions[k] >= task.actionCount()) return say("action " + std::to_string(k) + " is not an action");
    const TaskAction& a = task.action(actions[k]);
    const int c = space.coordinate(s, a.dimension) + a.delta;
    if (c < 0 || c >= space.dimension(a.dimension).count) return say("action " + std::to_string(k) + " leaves the state space");
    const StateIndex next = space.moved(s, a.dimension, a.delta);
    Outcome o;
    if (a.dimension == task.eventDimension()) {
      if (evaluateState(task, data, s, false) != Outcome::kTouch) {
        return say("action " + std::to_string(k) + " (" + a.name + ") is taken where it cannot happen");
      }
      if (task.evaluateMove(data, s, Task::kEventPlay, false) == Outcome::kCollision) {
        return say("action " + std::to_string(k) + " (" + a.name + ") collides as it plays");
      }
      s = next;
      event = true;
      o = evaluateState(task, data, s, true);
    } else {
      const StateIndex from = s;
      s = next;
      o = evaluateState(task, data, s, event);
      if (o != Outcome::kForbidden && o != Outcome::kCollision && task.evaluateMove(data, from, actions[k], event) == Outcome::kCollision) {
        return say("action " + std::to_string(k) + " (" + a.name + ") " +
                   (a.dimension == task.walkDimension() ? "walks into the scene" : "moves through the scene") + " on its way");
      }
      if (o == Outcome::kTouch && !event && task.eventOnTouch()) {
        if (task.evaluateMove(data, s, Task::kEventPlay, false) == Outcome::kCollision) {
          return say("action " + std::to_string(k) + " (" + a.name + ") touches, and what follows (" + task.eventName() + ") meets the body");
        }
        event = true;
        if (task.eventDimension() >= 0) s = space.moved(s, task.eventDimension(), +1);
        o = evaluateState(task, data, s, true);
      }
      if (o == Outcome::kRelease) {  // a pulled door let go of: it swings open
        s = space.moved(s, task.eventDimension(), +1);
        o = evaluateState(task, data, s, true);
      }
    }
    if (o == Outcome::kForbidden) return say("action " + std::to_string(k) + " (" + a.name + ") enters a forbidden state");
    if (o == Outcome::kCollision) return say("action " + std::to_string(k) + " (" + a.name + ") collides");
    if (o == Outcome::kGoal) {
      if (k + 1 != actions.size()) return say("the goal is reached before the last action");
      return true;
    }
  }
  return say(task.kind() == TaskKind::kDoor ? "the sequence ends before the character is through the door"
                                            : "the sequence ends before the object is lifted");
}

int editDistance(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<TrainingResult> learnVariants(const Task& task, const TrainingOptions& options, int variants) {
  if (variants < 1 || variants > kMaxVariants) {
    throw std::invalid_argument("variants: expected an integer from 1 to " + std::to_string(kMaxVariants) + ", got " +
                                std::to_string(variants));
  }
  std::vector<TrainingResult> found;
  TrainingOptions o = options;
  for (int run = 0; run < 8 * variants && static_cast<int>(found.size()) < variants; ++run) {
    o.seed = options.seed + static_cast<std::uint64_t>(run);
    TrainingResult r = train(task, o);
    if (run == 0) {
      found.push_back(std::move(r));  // the first run is kept whatever happened: it is the main result
      continue;
    }
    if (!r.solved || !validateSolution(task, r.solution.actions)) continue;
    const bool duplicate = std::any_of(found.begin(), found.end(),
                                       [&](const TrainingResult& f) { return f.solution.actions == r.solution.actions; });
    if (!duplicate) found.push_back(std::move(r));
  }
  return found;
}

}  // namespace kine::learn
