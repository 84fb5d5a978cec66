// The health rule, and the server answering on loopback: /healthz fresh then stale, /readyz
// before and after the program says it is ready, /metrics in Prometheus's text format, and the
// pages a program adds.
#include "common/ops/status_server.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <prometheus/counter.h>
#include <prometheus/registry.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>
#include <vector>

namespace ribo {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(Health, FreshIsOkAndStaleIsUnavailableSayingForHowLong) {
  const Clock::time_point turned{seconds(100)};
  EXPECT_EQ(Health(turned, turned + seconds(30), seconds(30)).status, 200);
  const HealthAnswer stale = Health(turned, turned + seconds(31), seconds(30));
  EXPECT_EQ(stale.status, 503);
  EXPECT_EQ(stale.body, "the main loop has not turned for 31 s (the limit is 30 s)\n");
}

// A GET of `path` on 127.0.0.1:port, the whole answer.
std::string Get(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return "";
  }
  const std::string request = "GET " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  (void)::write(fd, request.data(), request.size());
  std::string answer;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) answer.append(buffer, n);
  ::close(fd);
  return answer;
}

int PortOf(const std::string& url) { return std::stoi(url.substr(url.rfind(':') + 1)); }

TEST(StatusServer, AnswersHealthReadinessAndMetrics) {
  auto registry = std::make_shared<prometheus::Registry>();
  prometheus::BuildCounter()
      .Name("ribo_things_total")
      .Help("Things")
      .Register(*registry)
      .Add({{"kind", "x"}})
      .Increment(3);
  auto server = StatusServer::Start("127.0.0.1:0", registry, milliseconds(300));
  ASSERT_TRUE(server.ok()) << server.error();
  const int port = PortOf((*server)->url());
  EXPECT_THAT((*server)->url(), StartsWith("http://127.0.0.1:"));

  EXPECT_THAT(Get(port, "/readyz"), StartsWith("HTTP/1.1 503"));
  (*server)->SetReady(true);
  EXPECT_THAT(Get(port, "/readyz"), StartsWith("HTTP/1.1 200"));

  EXPECT_THAT(Get(port, "/healthz"), StartsWith("HTTP/1.1 200"));
  std::this_thread::sleep_for(milliseconds(1200));  // The loop stops turning.
  const std::string stale = Get(port, "/healthz");
  EXPECT_THAT(stale, StartsWith("HTTP/1.1 503"));
  EXPECT_THAT(stale, HasSubstr("the main loop has not turned for 1 s"));
  (*server)->Turned();
  EXPECT_THAT(Get(port, "/healthz"), StartsWith("HTTP/1.1 200"));

  const std::string metrics = Get(port, "/metrics");
  EXPECT_THAT(metrics, HasSubstr("Content-Type: text/plain; version=0.0.4"));
  EXPECT_THAT(metrics, HasSubstr("# TYPE ribo_things_total counter\n"));
  EXPECT_THAT(metrics, HasSubstr("ribo_things_total{kind=\"x\"} 3\n"));
}

TEST(StatusServer, ServesAddedPagesAtTheirPathsAloneWithBodiesAskedForAtEachRequest) {
  int asked = 0;
  std::vector<StatusPage> pages;
  pages.push_back({"/", "text/html; charset=utf-8", [] { return std::string("<p>root</p>"); }});
  pages.push_back({"/view.json", "application/json",
                   [&asked] { return "{\"asked\":" + std::to_string(++asked) + "}"; }});
  auto server = StatusServer::Start("127.0.0.1:0", std::make_shared<prometheus::Registry>(),
                                    seconds(10), pages);
  ASSERT_TRUE(server.ok()) << server.error();
  const int port = PortOf((*server)->url());
  const std::string root = Get(port, "/");
  EXPECT_THAT(root, StartsWith("HTTP/1.1 200"));
  EXPECT_THAT(root, HasSubstr("Content-Type: text/html; charset=utf-8"));
  EXPECT_THAT(root, HasSubstr("<p>root</p>"));
  EXPECT_THAT(Get(port, "/view.json"), HasSubstr("{\"asked\":1}"));
  EXPECT_THAT(Get(port, "/view.json?since=3"), HasSubstr("{\"asked\":2}"));
  // A path is matched whole: neither the root nor /metrics answers for a longer one.
  EXPECT_THAT(Get(port, "/elsewhere"), StartsWith("HTTP/1.1 404"));
  EXPECT_THAT(Get(port, "/metricsx"), StartsWith("HTTP/1.1 404"));
  EXPECT_THAT(Get(port, "/view.json/x"), StartsWith("HTTP/1.1 404"));
  EXPECT_THAT(Get(port, "/metrics"), StartsWith("HTTP/1.1 200"));
}

TEST(StatusServer, AnAddressItCannotTakeIsAnError) {
  auto registry = std::make_shared<prometheus::Registry>();
  auto first = StatusServer::Start("127.0.0.1:0", registry, seconds(1));
  ASSERT_TRUE(first.ok()) << first.error();
  const std::string taken = "127.0.0.1:" + std::to_string(PortOf((*first)->url()));
  auto second = StatusServer::Start(taken, registry, seconds(1));
  ASSERT_FALSE(second.ok());
  EXPECT_THAT(second.error(), HasSubstr("--metrics-bind " + taken + ": cannot listen"));
  auto portless = StatusServer::Start("localhost", registry, seconds(1));
  ASSERT_FALSE(portless.ok());
  EXPECT_THAT(portless.error(), HasSubstr("give HOST:PORT"));
}

}  // namespace
}  // namespace ribo
