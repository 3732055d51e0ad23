// Splitting a loop over independent items between two threads, for the long loops of the BVH
// reader and writer (the machines we target have two or more cores). Short loops run inline:
// starting a thread costs more than they do.
#pragma once

#include <thread>

namespace kine::formats::detail {

// Runs work(part, begin, end) over [0, count): inline as part 0 when count < min_split, else
// halves as parts 0 and 1 on two threads. The result must not depend on the split.
template <class Work>
void splitInTwo(int count, int min_split, const Work& work) {
  if (count < min_split) {
    work(0, 0, count);
    return;
  }
  const int half = count / 2;
  std::thread other([&] { work(1, half, count); });
  work(0, 0, half);
  other.join();
}

}  // namespace kine::formats::detail
