// The pure parts of a master: which endpoints need keys, the ZAP decisions, the progress line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/net/endpoint_policy.h"
#include "master/cluster/zap_handler.h"
#include "master/sweep/progress_line.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;

TEST(EndpointPolicy, LoopbackEndpoints) {
  for (const char* endpoint :
       {"tcp://127.0.0.1:5555", "tcp://127.0.0.1:*", "tcp://127.1.2.3:1", "tcp://localhost:5555",
        "tcp://[::1]:5555", "tcp://lo:5555", "ipc:///tmp/ribo.sock", "inproc://x"}) {
    EXPECT_TRUE(IsLoopbackEndpoint(endpoint)) << endpoint;
  }
}

TEST(EndpointPolicy, EveryOtherEndpointReachesBeyondThisMachine) {
  for (const char* endpoint :
       {"tcp://0.0.0.0:5555", "tcp://*:5555", "tcp://10.0.0.5:5555", "tcp://eth0:5555",
        "tcp://[::]:5555", "tcp://127.0.0.1.evil:1", "tcp://127.0.0.256:1", "tcp://128.0.0.1:1",
        "tcp://127.0.0:1", "tcp://localhost.example.com:1", "udp://127.0.0.1:1", "tcp://"}) {
    EXPECT_FALSE(IsLoopbackEndpoint(endpoint)) << endpoint;
  }
}

TEST(EndpointPolicy, KeysOrAnExplicitFlagAllowOtherAddresses) {
  EXPECT_EQ(BindRefusal("tcp://127.0.0.1:*", false, false), "");
  EXPECT_THAT(BindRefusal("tcp://0.0.0.0:5555", false, false),
              HasSubstr("refusing to listen on tcp://0.0.0.0:5555 without keys"));
  EXPECT_THAT(BindRefusal("tcp://0.0.0.0:5555", false, false), HasSubstr("--insecure-bind"));
  EXPECT_EQ(BindRefusal("tcp://0.0.0.0:5555", true, false), "");
  EXPECT_EQ(BindRefusal("tcp://0.0.0.0:5555", false, true), "");
}

std::vector<std::string> CurveRequest(const std::string& binary_key) {
  return {"1.0", "7", "ribo", "10.0.0.9", "", "CURVE", binary_key};
}

TEST(ZapDecision, ListedKeysAreAcceptedWithTheirNames) {
  const std::string binary(kBinaryKeyLength, '\x01');
  AllowList allowed;
  allowed.Add(AuthorizedKey{Z85FromBinaryKey(binary), "node-7", "keys:1"});
  const ZapReply reply = DecideZap(allowed, CurveRequest(binary));
  EXPECT_EQ(reply.status_code, "200");
  EXPECT_EQ(reply.user_id, "node-7");
  EXPECT_EQ(reply.address, "10.0.0.9");
}

TEST(ZapDecision, UnlistedKeysAreRefusedAndNamed) {
  const std::string binary(kBinaryKeyLength, '\x02');
  AllowList allowed;
  allowed.Add(AuthorizedKey{Z85FromBinaryKey(std::string(kBinaryKeyLength, '\x01')), "n", "k"});
  const ZapReply reply = DecideZap(allowed, CurveRequest(binary));
  EXPECT_EQ(reply.status_code, "400");
  EXPECT_EQ(reply.user_id, "");
  EXPECT_EQ(reply.public_key, Z85FromBinaryKey(binary));
}

TEST(ZapDecision, OtherMechanismsAndMalformedRequestsAreRefused) {
  AllowList allowed;
  allowed.Add(AuthorizedKey{Z85FromBinaryKey(std::string(kBinaryKeyLength, '\x01')), "n", "k"});
  EXPECT_EQ(DecideZap(allowed, {"1.0", "1", "ribo", "a", "", "NULL"}).status_code, "400");
  EXPECT_EQ(DecideZap(allowed, {"1.0", "1", "ribo", "a", "", "PLAIN", "user", "pw"}).status_code,
            "400");
  EXPECT_EQ(DecideZap(allowed, CurveRequest("short")).status_code, "400");
  EXPECT_EQ(DecideZap(allowed, {"2.0", "1", "ribo", "a", "", "CURVE", "x"}).status_code, "500");
  EXPECT_EQ(DecideZap(allowed, {"1.0"}).status_code, "500");
}

TEST(ResolveBindEndpoint, NamesBecomeAddressesAndTheRestStays) {
  EXPECT_EQ(*ResolveBindEndpoint("tcp://localhost:5555"), "tcp://127.0.0.1:5555");
  EXPECT_EQ(*ResolveBindEndpoint("tcp://localhost:*"), "tcp://127.0.0.1:*");
  EXPECT_EQ(*ResolveBindEndpoint("tcp://*:5555"), "tcp://*:5555");
  EXPECT_EQ(*ResolveBindEndpoint("tcp://10.1.2.3:5555"), "tcp://10.1.2.3:5555");
  EXPECT_EQ(*ResolveBindEndpoint("tcp://lo:5555"), "tcp://lo:5555");
  EXPECT_EQ(*ResolveBindEndpoint("tcp://[::1]:5555"), "tcp://[::1]:5555");
  EXPECT_EQ(*ResolveBindEndpoint("ipc:///tmp/x"), "ipc:///tmp/x");
  EXPECT_FALSE(ResolveBindEndpoint("tcp://localhost").ok());
  EXPECT_FALSE(ResolveBindEndpoint("tcp://localhost:").ok());
  const auto unknown = ResolveBindEndpoint("tcp://no-such-host.invalid:5555");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().find("no-such-host.invalid is neither"), std::string::npos);
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

TEST(ProgressLine, SaysWhatHoldsTheSweepBack) {
  SweepProgress progress;
  progress.runs_total = 4;
  const std::string plain = ProgressLine::Format(progress, 1, 10.0, 60.0);
  EXPECT_EQ(plain.find(" | 3 jobs"), std::string::npos);
  const std::string waiting = ProgressLine::Format(progress, 1, 0.0, std::nullopt,
                                                   "3 jobs to verify wait for 1 more workers");
  EXPECT_EQ(waiting, ProgressLine::Format(progress, 1, 0.0, std::nullopt) +
                         " | 3 jobs to verify wait for 1 more workers");
}

}  // namespace
}  // namespace ribo
