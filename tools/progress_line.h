// The self-overwriting progress line on stderr of kine learn, demo, reproduce, a folder
// convert and batch run: the count against its limit ("epoch 1,200 of 50,000", "174 of 600
// files"), the time so far and an estimate of the time left, redrawn at most 10 times a
// second, and only on a terminal (a pipe or a log file gets no carriage returns).
// progressText and RedrawLimit are pure, so the line's format and its rate are tested
// without a clock.
#pragma once

#include <string>

namespace kine::cli {

// 1200 -> "1,200".
std::string groupedNumber(long long n);
// A duration for people: "< 1 s", "42 s", "3 min 05 s", "2 h 07 min".
std::string durationText(double seconds);

struct ProgressState {
  std::string label;         // how the line starts: "kine learn fk"
  std::string unit;          // "epoch" (written before the count) or "files" (after it)
  bool unit_first = false;   // "epoch 1,200 of 50,000" rather than "174 of 600 files"
  long long done = 0;        // 0 to total
  long long total = 0;       // the limit; > 0
  double elapsed_seconds = 0.0;
  std::string details;       // after the count: "states visited 3,456, best 7"
  // The job may end before its limit (learning stops once solved): the estimate is then a
  // bound, "at most 1 min 35 s left", rather than "about 1 min 35 s left".
  bool may_end_early = false;
};

// "kine learn fk: epoch 1,200 of 50,000, states visited 3,456, best 7, 2.3 s, at most 1 min
// 35 s left". The time left is the rate so far over what remains; it is left out for the
// first second and until the first unit is done.
std::string progressText(const ProgressState& state);

// At most one redraw per `interval_seconds` (0.1: 10 a second). Times are any monotonic
// seconds; the first call is always due.
class RedrawLimit {
 public:
  explicit RedrawLimit(double interval_seconds = 0.1) : interval_(interval_seconds) {}
  bool due(double now_seconds);

 private:
  double interval_;
  double last_ = 0.0;
  bool drawn_ = false;
};

// The line itself: show() draws when stderr is a terminal and a redraw is due (or `force`),
// clear() takes it away before other output. Not thread-safe: callers on several threads
// hold a lock around it.
class ProgressLine {
 public:
  ProgressLine();
  void show(const ProgressState& state, bool force = false);
  void clear();
  bool enabled() const { return terminal_; }

 private:
  bool terminal_;
  bool shown_ = false;
  RedrawLimit limit_;
};

}  // namespace kine::cli
