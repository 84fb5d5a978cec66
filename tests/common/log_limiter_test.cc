// The rate limit of peer-caused log lines, with time passed in.
#include "common/util/log_limiter.h"

#include <gtest/gtest.h>

namespace ribo {
namespace {

using std::chrono::seconds;

TEST(LogLimiter, LimitsEachPeerAndTheTotalPerWindowAndCountsWhatItLeavesOut) {
  LogLimiter limiter(2, 3, seconds(10));
  const LogLimiter::Clock::time_point t0{};
  std::uint64_t left_out = 99;
  EXPECT_TRUE(limiter.Allow("a", t0, &left_out));
  EXPECT_EQ(left_out, 0u);
  EXPECT_TRUE(limiter.Allow("a", t0, &left_out));
  EXPECT_FALSE(limiter.Allow("a", t0, &left_out));  // a's two lines are used.
  EXPECT_TRUE(limiter.Allow("b", t0, &left_out));
  EXPECT_EQ(left_out, 1u);                          // a's third was left out.
  EXPECT_FALSE(limiter.Allow("c", t0, &left_out));  // Three lines in all.
  EXPECT_FALSE(limiter.Allow("c", t0 + seconds(9), &left_out));
  // A new window: the next line says how many were left out since the last one written.
  EXPECT_TRUE(limiter.Allow("a", t0 + seconds(10), &left_out));
  EXPECT_EQ(left_out, 2u);
  EXPECT_EQ(limiter.suppressed_total(), 3u);
}

TEST(LogLimiter, AFloodFromManyPeersStaysWithinTheTotal) {
  LogLimiter limiter(5, 50, seconds(60));
  const LogLimiter::Clock::time_point t0{};
  std::uint64_t left_out = 0;
  int written = 0;
  for (int i = 0; i < 5000; ++i)
    written += limiter.Allow("peer" + std::to_string(i), t0, &left_out);
  EXPECT_EQ(written, 50);
  EXPECT_EQ(limiter.suppressed_total(), 4950u);
}

TEST(Printable, BoundsAndCleansPeerStrings) {
  EXPECT_EQ(Printable("host-1"), "host-1");
  EXPECT_EQ(Printable(std::string(65536, 'x')), std::string(64, 'x') + "...");
  EXPECT_EQ(Printable(std::string("a\nb\x01\xff", 5)), "a?b??");
  EXPECT_EQ(Printable("abcdef", 3), "abc...");
}

TEST(LogLimiter, TheNoteOfLinesLeftOutIsEmptyWhenNoneWere) {
  EXPECT_EQ(LeftOutNote(0), "");
  EXPECT_EQ(LeftOutNote(7), " (7 lines like it left out)");
}

}  // namespace
}  // namespace ribo
