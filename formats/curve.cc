#include "formats/curve.h"

#include <cstdio>

namespace kine::formats {

std::string curveCsv(const std::vector<learn::CurvePoint>& curve) {
  std::string out = "epoch,actions,average_actions,greedy_length,elapsed_seconds\n";
  char buf[160];
  for (const learn::CurvePoint& p : curve) {
    std::snprintf(buf, sizeof buf, "%d,%d,%.4f,", p.epoch, p.actions, p.average);
    out += buf;
    if (p.greedy_length >= 0) out += std::to_string(p.greedy_length);
    std::snprintf(buf, sizeof buf, ",%.6f\n", p.elapsed_seconds);
    out += buf;
  }
  return out;
}

}  // namespace kine::formats
