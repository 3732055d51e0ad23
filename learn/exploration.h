// Exploration policies: they read the Q table and choose an action; they never write it.
// Default: epsilon-greedy with an exponentially decaying epsilon and random tie-breaks among
// equal values. With Q starting at 0 and only illegal moves punished, the greedy choice
// already prefers untried actions to known-bad ones, so early epochs end quickly in
// collisions and forbidden states, later ones wander further, and once the goal's value has
// spread back the length settles at the solution: the paper's Figure 2.
#pragma once

#include <cmath>
#include <random>

#include "learn/q_table.h"

namespace kine::learn {

struct EpsilonGreedy {
  double start = 0.2;          // epsilon in the first epoch
  double end = 0.02;            // epsilon it decays toward
  double decay_epochs = 100.0;  // e-folding time of the decay, in epochs

  double at(int epoch) const { return end + (start - end) * std::exp(-epoch / decay_epochs); }
};

// The best action in s; ties broken uniformly with `rng`, or toward the lowest index when
// rng is null (deterministic rollouts).
int greedyAction(const QTable& q, StateIndex s, std::mt19937_64* rng);
// With probability epsilon a uniformly random action, else greedyAction with random ties.
int selectAction(const QTable& q, StateIndex s, double epsilon, std::mt19937_64& rng);

}  // namespace kine::learn
