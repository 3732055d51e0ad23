// The progress line's text and its redraw rate, without a clock: times are given, and the
// expected texts are written out by hand.
#include "tools/progress_line.h"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace kine::cli {
namespace {

TEST(ProgressLine, NumbersAreGroupedByThousands) {
  const std::vector<std::pair<long long, std::string>> cases = {
      {0, "0"}, {999, "999"}, {1000, "1,000"}, {1200, "1,200"}, {50000, "50,000"}, {2000000, "2,000,000"}, {-1234567, "-1,234,567"}};
  for (const auto& [n, text] : cases) EXPECT_EQ(groupedNumber(n), text) << n;
}

TEST(ProgressLine, DurationsAreForPeople) {
  const std::vector<std::pair<double, std::string>> cases = {{0.0, "< 1 s"},       {0.4, "< 1 s"},          {42.0, "42 s"},
                                                             {59.4, "59 s"},       {185.0, "3 min 05 s"},   {7620.0, "2 h 07 min"}};
  for (const auto& [seconds, text] : cases) EXPECT_EQ(durationText(seconds), text) << seconds;
}

TEST(ProgressLine, LearningShowsTheEpochLimitAndABoundOnTheTimeLeft) {
  // 600 epochs a second: 48,800 more take 81.3 s, if it is not solved before.
  const ProgressState s{"kine learn fk", "epoch", true, 1200, 50000, 2.0, "states visited 3,456, best 7", true};
  EXPECT_EQ(progressText(s), "kine learn fk: epoch 1,200 of 50,000, states visited 3,456, best 7, 2.0 s, at most 1 min 21 s left");
}

TEST(ProgressLine, FilesShowTheLimitAndTheTimeLeft) {
  // 58 files a second: 426 more take 7.3 s.
  EXPECT_EQ(progressText({"kine convert", "files", false, 174, 600, 3.0, "", false}), "kine convert: 174 of 600 files, 3.0 s, about 7 s left");
  EXPECT_EQ(progressText({"kine convert", "files", false, 599, 600, 3.0, "", false}), "kine convert: 599 of 600 files, 3.0 s, under a second left");
}

TEST(ProgressLine, NoEstimateInTheFirstSecondBeforeTheFirstUnitOrAfterTheLast) {
  EXPECT_EQ(progressText({"kine learn fk6", "epoch", true, 1, 20000, 0.001, "best none", true}), "kine learn fk6: epoch 1 of 20,000, best none, 0.0 s");
  EXPECT_EQ(progressText({"kine batch run", "jobs finished", false, 0, 4, 1.5, "0 failed, 2 running", false}),
            "kine batch run: 0 of 4 jobs finished, 0 failed, 2 running, 1.5 s");
  EXPECT_EQ(progressText({"kine batch run", "jobs finished", false, 4, 4, 1.5, "0 failed, 0 running", false}),
            "kine batch run: 4 of 4 jobs finished, 0 failed, 0 running, 1.5 s");
}

TEST(ProgressLine, TheFirstCallIsDrawnThenAtMostTenASecond) {
  RedrawLimit limit(0.1);
  EXPECT_TRUE(limit.due(5.0));
  EXPECT_FALSE(limit.due(5.05));
  EXPECT_FALSE(limit.due(5.099));
  EXPECT_TRUE(limit.due(5.125));
  EXPECT_FALSE(limit.due(5.2));
  EXPECT_TRUE(limit.due(5.25));
}

TEST(ProgressLine, AnUpdateEveryMillisecondForTenSecondsDrawsAtMostTenTimesInAnySecond) {
  RedrawLimit limit(0.1);
  std::vector<int> drawnAt;  // milliseconds
  for (int ms = 0; ms < 10000; ++ms) {
    if (limit.due(ms / 1000.0)) drawnAt.push_back(ms);
  }
  ASSERT_FALSE(drawnAt.empty());
  for (std::size_t k = 0; k < drawnAt.size(); ++k) {
    std::size_t inWindow = 0;
    for (std::size_t j = k; j < drawnAt.size() && drawnAt[j] < drawnAt[k] + 1000; ++j) ++inWindow;
    EXPECT_LE(inWindow, 10u) << "a second from " << drawnAt[k] << " ms";
  }
  EXPECT_GE(drawnAt.size(), 90u);  // and it does keep drawing: about 100 in 10 s
}

}  // namespace
}  // namespace kine::cli
