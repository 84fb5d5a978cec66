// Envelope framing: round trips, malformed bytes, and job envelopes merged from their parts.
#include "common/net/envelope.h"

#include <gtest/gtest.h>

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

TEST(Envelope, RoundTripStampsTheVersion) {
  pb::Envelope hello;
  hello.mutable_hello()->set_credit(3);
  Result<pb::Envelope> back = DecodeEnvelope(EncodeEnvelope(hello));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->protocol_version(), kProtocolVersion);
  EXPECT_EQ(back->hello().credit(), 3u);
  EXPECT_EQ(BodyName(*back), "hello");
}

TEST(Envelope, MalformedAndEmptyAreErrors) {
  EXPECT_FALSE(DecodeEnvelope(std::string("\xff\xff\xff", 3)).ok());
  EXPECT_FALSE(DecodeEnvelope("").ok());  // Parses, but has no body.
}

TEST(Envelope, JobEnvelopeCarriesTheJobAndItsStamp) {
  pb::EvaluationJob job;
  job.mutable_key()->set_run(4);
  job.mutable_key()->set_generation(5);
  job.mutable_key()->set_individual(6);
  job.set_fold_pattern("..L.......");
  job.mutable_ribbon()->set_motor_spacing(10);
  const OutgoingJob outgoing = ToOutgoing(job);
  EXPECT_EQ(outgoing.run, 4u);
  EXPECT_EQ(outgoing.individual, 6u);
  Result<pb::Envelope> envelope = DecodeEnvelope(EncodeJobEnvelope(outgoing.job, "sweep-x", 7, 2));
  ASSERT_TRUE(envelope.ok()) << envelope.error();
  EXPECT_EQ(envelope->protocol_version(), kProtocolVersion);
  ASSERT_TRUE(envelope->has_job());
  pb::EvaluationJob expected = job;
  expected.set_sweep_id("sweep-x");
  expected.set_epoch(7);
  expected.set_attempt(2);
  EXPECT_EQ(envelope->job().SerializeAsString(), expected.SerializeAsString());
}

TEST(Envelope, BytesOverTheLimitAreRefusedBeforeParsing) {
  const std::string huge(kMaxMessageBytes + 1, '\0');
  auto decoded = DecodeEnvelope(huge);
  ASSERT_FALSE(decoded.ok());
  EXPECT_NE(decoded.error().find("over the limit"), std::string::npos) << decoded.error();
}

}  // namespace
}  // namespace ribo
