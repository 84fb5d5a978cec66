// The rules of verification: when answers agree, what the agreed result is, whom it
// contradicts, and how many more workers a job waits for.
#include "master/cluster/verification.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

pb::EvaluationResult Result(double fitness, std::uint32_t attempt = 0, double seconds = 1.0) {
  pb::EvaluationResult result;
  result.set_sweep_id("sweep");
  result.mutable_key()->set_individual(3);
  result.set_attempt(attempt);
  result.set_status(pb::OK);
  result.set_fitness(fitness);
  result.set_compute_time_s(seconds);
  return result;
}

TEST(Votes, NoAnswerOrOneIsNoAgreementAndWaitsForTwoOrOneMoreWorkers) {
  Votes votes;
  EXPECT_FALSE(votes.Agreed());
  EXPECT_EQ(votes.MoreWorkersNeeded(), 2u);
  votes.Add("a", Result(1.0));
  EXPECT_FALSE(votes.Agreed());
  EXPECT_EQ(votes.MoreWorkersNeeded(), 1u);
  EXPECT_TRUE(votes.AnsweredBy("a"));
  EXPECT_FALSE(votes.AnsweredBy("b"));
}

// Honest workers differ in the attempt they answered and the time they took, never in the
// outcome; what the job cost is the time of every answer.
TEST(Votes, AnswersThatDifferOnlyInAttemptAndTimeAgreeAndTheirTimesAdd) {
  Votes votes;
  votes.Add("a", Result(2.5, /*attempt=*/0, /*seconds=*/1.5));
  votes.Add("b", Result(2.5, /*attempt=*/3, /*seconds=*/2.0));
  const std::optional<Agreement> agreed = votes.Agreed();
  ASSERT_TRUE(agreed);
  EXPECT_EQ(agreed->worker, "a");
  EXPECT_EQ(agreed->result.attempt(), 0u);
  EXPECT_EQ(agreed->result.fitness(), 2.5);
  EXPECT_EQ(agreed->result.compute_time_s(), 3.5);
  EXPECT_THAT(agreed->contradicted, IsEmpty());
}

TEST(Votes, ATimeThatIsNotFiniteAddsNothing) {
  Votes votes;
  votes.Add("a", Result(2.5, 0, std::numeric_limits<double>::infinity()));
  votes.Add("b", Result(2.5, 0, 2.0));
  ASSERT_TRUE(votes.Agreed());
  EXPECT_EQ(votes.Agreed()->result.compute_time_s(), 2.0);
}

TEST(Votes, TwoAnswersThatDifferCallForAThirdWhichDecides) {
  Votes votes;
  votes.Add("liar", Result(42.0));
  votes.Add("honest", Result(1.0));
  EXPECT_FALSE(votes.Agreed());
  EXPECT_EQ(votes.MoreWorkersNeeded(), 1u);
  votes.Add("judge", Result(1.0, 1));
  const std::optional<Agreement> agreed = votes.Agreed();
  ASSERT_TRUE(agreed);
  EXPECT_EQ(agreed->worker, "honest");
  EXPECT_EQ(agreed->result.fitness(), 1.0);
  EXPECT_EQ(agreed->result.compute_time_s(), 3.0);
  EXPECT_THAT(agreed->contradicted, ElementsAre("liar"));
}

// Three answers, all different: a fourth worker is needed, and so on.
TEST(Votes, EveryAnswerUnlikeTheOthersAsksForOneWorkerMore) {
  Votes votes;
  votes.Add("a", Result(1.0));
  votes.Add("b", Result(2.0));
  votes.Add("c", Result(3.0));
  EXPECT_FALSE(votes.Agreed());
  EXPECT_EQ(votes.MoreWorkersNeeded(), 1u);
  votes.Add("d", Result(2.0));
  ASSERT_TRUE(votes.Agreed());
  EXPECT_EQ(votes.Agreed()->worker, "b");
  EXPECT_THAT(votes.Agreed()->contradicted, ElementsAre("a", "c"));
}

TEST(Votes, AnyFieldOfTheOutcomeMatters) {
  Votes votes;
  pb::EvaluationResult other_pattern = Result(1.0);
  other_pattern.set_fold_pattern("L.R");
  votes.Add("a", Result(1.0));
  votes.Add("b", other_pattern);
  EXPECT_FALSE(votes.Agreed());
}

TEST(Votes, AForgottenAnswerNoLongerCounts) {
  Votes votes;
  votes.Add("quarantined", Result(1.0));
  votes.Add("honest", Result(2.0));
  EXPECT_TRUE(votes.Forget("quarantined"));
  EXPECT_FALSE(votes.Forget("quarantined"));
  EXPECT_FALSE(votes.AnsweredBy("quarantined"));
  EXPECT_EQ(votes.size(), 1u);
  votes.Add("other", Result(1.0));
  EXPECT_FALSE(votes.Agreed()) << "the forgotten answer agreed with this one";
  votes.Clear();
  EXPECT_EQ(votes.size(), 0u);
  EXPECT_EQ(votes.MoreWorkersNeeded(), 2u);
}

}  // namespace
}  // namespace ribo
