#include "formats/curve.h"

#include <gtest/gtest.h>

namespace kine::formats {
namespace {

std::vector<learn::CurvePoint> sample() {
  std::vector<learn::CurvePoint> c;
  for (int e = 1; e <= 120; ++e) c.push_back({e, e < 100 ? 2 + e / 10 : 5, 3.5 + e * 0.01, e >= 100 ? 5 : -1, e * 1e-4});
  return c;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(CurveCsv, OneRowPerEpochWithTheDocumentedColumns) {
  const std::string csv = curveCsv(sample());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "epoch,actions,average_actions,greedy_length,elapsed_seconds");
  EXPECT_EQ(count(csv, "\n"), 121);
  EXPECT_NE(csv.find("\n1,2,3.5100,,0.000100\n"), std::string::npos) << csv.substr(0, 200);
  EXPECT_NE(csv.find("\n120,5,4.7000,5,0.012000\n"), std::string::npos);
}

}  // namespace
}  // namespace kine::formats
