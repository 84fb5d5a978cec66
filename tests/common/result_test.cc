// The error idiom: Status and Result carry an Error, say the same of success, and keep its kind.
#include "common/util/result.h"

#include <gtest/gtest.h>

namespace ribo {
namespace {

Result<int> Half(int n) {
  if (n % 2 != 0) return Error{std::to_string(n) + " is odd"};
  return n / 2;
}

TEST(Result, AValueOrAnError) {
  const Result<int> four = Half(8);
  ASSERT_TRUE(four.ok());
  EXPECT_EQ(*four, 4);
  EXPECT_TRUE(four.status().ok());
  const Result<int> odd = Half(3);
  ASSERT_FALSE(odd.ok());
  EXPECT_EQ(odd.error(), "3 is odd");
  EXPECT_EQ(odd.failure().kind, ErrorKind::kInvalidInput);
  EXPECT_EQ(odd.status().error(), "3 is odd");
}

TEST(Result, StatusAndResultBothSayNothingOfSuccess) {
  EXPECT_EQ(Status::Ok().error(), "");
  EXPECT_EQ(Half(2).error(), "");
}

TEST(Result, FailuresAreOfWhatRiboDependsOnAndKeepTheirKindWithin) {
  const Status written = Failure("out/x: cannot write");
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(written.failure().kind, ErrorKind::kFailed);
  const Error within = written.failure().Within("sweep: ");
  EXPECT_EQ(within.message, "sweep: out/x: cannot write");
  EXPECT_EQ(within.kind, ErrorKind::kFailed);
}

}  // namespace
}  // namespace ribo
