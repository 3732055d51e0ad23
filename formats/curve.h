// Learning curves as files: CSV (one row per epoch) and an SVG plot in the manner of the
// paper's Figure 2: average low-level actions per epoch against epochs.
#pragma once

#include <string>
#include <vector>

#include "learn/trainer.h"

namespace kine::formats {

// Columns: epoch, actions, average_actions, greedy_length (empty when none), elapsed_seconds.
std::string curveCsv(const std::vector<learn::CurvePoint>& curve);

struct CurveSeries {
  std::string label;                     // "fk, seed 1"
  const std::vector<learn::CurvePoint>* curve = nullptr;
  int epochs_to_solution = -1;           // marked with a dashed vertical line
  int solution_length = -1;              // marked with a dotted horizontal line
};

// One plot, every series in its own colour: the moving average as a line over the raw
// actions per epoch as faint dots, with axes, ticks, labels and a legend.
std::string curveSvg(const std::vector<CurveSeries>& series, const std::string& title);

}  // namespace kine::formats
