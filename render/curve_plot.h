// The learning curve as a picture, in the manner of the paper's Figure 2: average low-level
// actions per epoch against epochs. It is drawn through the picture model (render/picture.h),
// so it is written by the same SVG writer as the filmstrips (and could be a PNG as well).
// The curve's CSV file is formats/curve.h.
#pragma once

#include <string>
#include <vector>

#include "learn/trainer.h"
#include "render/picture.h"

namespace kine::render {

struct CurveSeries {
  std::string label;                     // "fk, seed 1"
  const std::vector<learn::CurvePoint>* curve = nullptr;
  int epochs_to_solution = -1;           // marked with a dashed vertical line
  int solution_length = -1;              // marked with a dotted horizontal line
};

// One plot, 800 x 480 pixels, every series in its own colour: the moving average as a line
// over the raw actions per epoch as faint dots, the greedy solution length as a thin line,
// with axes, ticks, labels and a legend.
Picture curvePicture(const std::vector<CurveSeries>& series, const std::string& title);

// curvePicture written as SVG (render/svg.h).
std::string curveSvg(const std::vector<CurveSeries>& series, const std::string& title);

}  // namespace kine::render
