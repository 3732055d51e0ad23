// Learning curves as a file: CSV, one row per epoch. The curve's picture (the SVG in the
// manner of the paper's Figure 2) is render/curve_plot.h.
#pragma once

#include <string>
#include <vector>

#include "learn/trainer.h"

namespace kine::formats {

// Columns: epoch, actions, average_actions, greedy_length (empty when none), elapsed_seconds.
std::string curveCsv(const std::vector<learn::CurvePoint>& curve);

}  // namespace kine::formats
