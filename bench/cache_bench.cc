// ribo-bench-cache: the memory one entry of the fitness cache takes (OutcomeCache), for fold
// patterns of 60, 150 and 300 segments: 100,000 distinct patterns inserted, glibc's heap in use
// (mallinfo2) before and after. Prints figures; asserts nothing.
#include <malloc.h>

#include <cstdio>
#include <memory>
#include <string>

#include "common/cli/guarded_main.h"
#include "master/sweep/outcome_cache.h"

namespace ribo {
namespace {

int Main(int /*argc*/, char** /*argv*/) {
  constexpr int kEntries = 100000;
  for (const std::size_t segments : {60U, 150U, 300U}) {
    const std::size_t before = mallinfo2().uordblks;
    auto cache = std::make_unique<OutcomeCache>(kEntries);
    for (int i = 0; i < kEntries; ++i) {
      std::string pattern(segments, '.');
      const std::string id = std::to_string(i);
      pattern.replace(0, id.size(), id);  // Distinct patterns of the full length.
      JobOutcome outcome;
      outcome.fitness = i;
      cache->Insert(pattern, CachedOutcome{outcome, {}});
    }
    const std::size_t after = mallinfo2().uordblks;
    std::printf("%3zu segments: %.0f bytes per cache entry (%d entries)\n", segments,
                static_cast<double>(after - before) / kEntries, kEntries);
  }
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-cache", &ribo::Main, argc, argv);
}
