// A deliberate data race inside a tbb::parallel_for, and a hand-over after it that is not one.
// The ThreadSanitizer suite passes only if TSan reports the first (so the suite can fail) and
// nothing else (so oneTBB is instrumented: an uninstrumented libtbb gets the hand-over reported).
#include <tbb/parallel_for.h>

#include <cstdio>
#include <vector>

int main() {
  std::vector<int> values(1 << 16, 1);
  long racy_sum = 0;
  tbb::parallel_for(0, static_cast<int>(values.size()), [&](int i) {
    values[static_cast<size_t>(i)] *= 2;
    racy_sum += values[static_cast<size_t>(i)];  // the race: every task adds to one long
  });
  long sum = 0;
  for (int v : values) sum += v;  // after the loop: ordered by its wait, not a race
  std::printf("%ld %ld\n", racy_sum, sum);
  return 0;
}
