#include "tools/progress_line.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace kine::cli {

namespace {
// The first second's rate says little (the first epoch, the first file): no estimate yet.
constexpr double kEstimateAfterSeconds = 1.0;
}  // namespace

std::string groupedNumber(long long n) {
  const bool negative = n < 0;
  std::string digits = std::to_string(negative ? -n : n);
  for (int k = static_cast<int>(digits.size()) - 3; k > 0; k -= 3) digits.insert(static_cast<std::size_t>(k), ",");
  return negative ? "-" + digits : digits;
}

std::string durationText(double seconds) {
  if (!(seconds >= 1.0)) return "< 1 s";
  const long long s = std::llround(seconds);
  char buf[48];
  if (s < 60) std::snprintf(buf, sizeof buf, "%lld s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  return buf;
}

std::string progressText(const ProgressState& p) {
  std::string line = p.label + ": ";
  const std::string count = groupedNumber(p.done) + " of " + groupedNumber(p.total);
  line += p.unit_first ? p.unit + " " + count : count + " " + p.unit;
  if (!p.details.empty()) line += ", " + p.details;
  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, ", %.1f s", p.elapsed_seconds);
  line += elapsed;
  if (p.done > 0 && p.done < p.total && p.elapsed_seconds >= kEstimateAfterSeconds) {
    const double left = p.elapsed_seconds / static_cast<double>(p.done) * static_cast<double>(p.total - p.done);
    line += left < 1.0 ? std::string(", under a second left") : (p.may_end_early ? ", at most " : ", about ") + durationText(left) + " left";
  }
  return line;
}

bool RedrawLimit::due(double now) {
  if (drawn_ && now - last_ < interval_) return false;
  drawn_ = true;
  last_ = now;
  return true;
}

ProgressLine::ProgressLine() : terminal_(::isatty(STDERR_FILENO) == 1) {}

void ProgressLine::show(const ProgressState& state, bool force) {
  if (!terminal_) return;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (!limit_.due(now) && !force) return;
  std::fprintf(stderr, "\r\033[K%s", progressText(state).c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::clear() {
  if (shown_) std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace kine::cli
