// ribo-bench-dispatch: the jobs per second one master sustains, with no-op workers that answer
// every job at once. A swarm thread plays `--workers` workers (one DEALER socket each) over TCP
// on loopback; the master side is the real Dispatcher, fed either by a trivial job source (the
// protocol alone) or by the real SweepCore (NEAT, decoding, bookkeeping included). Prints
// figures; asserts nothing.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "common/cli/guarded_main.h"
#include "common/net/envelope.h"
#include "common/util/sample_statistics.h"
#include "master/cluster/dispatcher.h"
#include "master/sweep/sweep_core.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using Clock = std::chrono::steady_clock;

// Endless jobs with a fixed pattern: the dispatcher's cost alone.
class EndlessSource : public JobSource {
 public:
  std::optional<OutgoingJob> NextJob() override {
    pb::EvaluationJob job;
    job.mutable_key()->set_run(static_cast<std::uint32_t>(next_ >> 20));
    job.mutable_key()->set_individual(static_cast<std::uint32_t>(next_ & 0xfffff));
    ++next_;
    job.set_fold_pattern(std::string(60, '.'));
    return ToOutgoing(job);
  }
  ResultVerdict Accept(const pb::EvaluationResult& /*result*/,
                       const ResultOrigin& /*origin*/) override {
    ++accepted;
    return {};
  }
  std::uint64_t accepted = 0;

 private:
  std::uint64_t next_ = 0;
};

// The sweep core as the master runs it; counts what it accepts.
class CoreSource : public JobSource {
 public:
  explicit CoreSource(SweepCore& core) : core_(core) {}
  std::optional<OutgoingJob> NextJob() override { return core_.NextJob(); }
  ResultVerdict Accept(const pb::EvaluationResult& result, const ResultOrigin& origin) override {
    ++accepted;
    Result<ResultVerdict> verdict = core_.Accept(result, origin);
    if (!verdict) return {};
    return *verdict;
  }
  std::uint64_t accepted = 0;

 private:
  SweepCore& core_;
};

// Many no-op workers in one thread: say hello, answer each job with a fitness made from its key.
void Swarm(const std::string& endpoint, int workers, std::uint32_t credit,
           const std::atomic<bool>& stop) {
  zmq::context_t context(1);
  std::vector<std::unique_ptr<zmq::socket_t>> sockets;
  std::vector<zmq::pollitem_t> items;
  pb::Envelope hello;
  hello.mutable_hello()->set_credit(credit);
  hello.mutable_hello()->set_model_version(kModelVersion);
  hello.mutable_hello()->set_host("swarm");
  const std::string hello_bytes = EncodeEnvelope(hello);
  for (int i = 0; i < workers; ++i) {
    auto socket = std::make_unique<zmq::socket_t>(context, zmq::socket_type::dealer);
    socket->set(zmq::sockopt::linger, 0);
    socket->connect(endpoint);
    socket->send(zmq::buffer(hello_bytes), zmq::send_flags::none);
    items.push_back({socket->handle(), 0, ZMQ_POLLIN, 0});
    sockets.push_back(std::move(socket));
  }
  auto last_beat = Clock::now();
  pb::Envelope beat;
  beat.mutable_heartbeat();
  const std::string beat_bytes = EncodeEnvelope(beat);
  while (!stop) {
    zmq::poll(items.data(), items.size(), std::chrono::milliseconds(50));
    for (std::size_t i = 0; i < sockets.size(); ++i) {
      if (!(items[i].revents & ZMQ_POLLIN)) continue;
      zmq::message_t message;
      while (sockets[i]->recv(message, zmq::recv_flags::dontwait)) {
        Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
        if (!envelope || !envelope->has_job()) continue;
        const pb::EvaluationJob& job = envelope->job();
        pb::Envelope reply;
        pb::EvaluationResult& result = *reply.mutable_result();
        result.set_sweep_id(job.sweep_id());
        result.set_epoch(job.epoch());
        *result.mutable_key() = job.key();
        result.set_attempt(job.attempt());
        result.set_status(pb::OK);
        result.set_fitness(
            static_cast<double>((job.key().individual() * 7919 + job.key().generation()) % 97));
        const auto segments = static_cast<std::uint32_t>(job.fold_pattern().size());
        result.set_segments(segments);
        const std::uint32_t spacing = job.ribbon().motor_spacing();
        result.set_motors(spacing > 0 && segments >= spacing ? segments / spacing - 1 : 0);
        result.set_fold_pattern(job.fold_pattern());
        const std::string bytes = EncodeEnvelope(std::move(reply));
        sockets[i]->send(zmq::buffer(bytes), zmq::send_flags::dontwait);
      }
    }
    if (Clock::now() - last_beat > std::chrono::milliseconds(500)) {
      for (auto& socket : sockets) socket->send(zmq::buffer(beat_bytes), zmq::send_flags::dontwait);
      last_beat = Clock::now();
    }
  }
}

// CPU time of the calling thread: the master loop's own cost, whatever else the machine runs.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Window {
  double jobs_per_s;      // Wall clock.
  double jobs_per_cpu_s;  // Per second of the master thread's CPU time.
};

// Jobs per second over `windows` windows of `seconds`, after the swarm has joined.
template <class Source>
std::vector<Window> Measure(Dispatcher& dispatcher, Source& source, int workers, int windows,
                            double seconds) {
  const auto join_until = Clock::now() + std::chrono::seconds(30);
  while (static_cast<int>(dispatcher.workers()) < workers && Clock::now() < join_until) {
    dispatcher.Poll(std::chrono::milliseconds(10), source);
  }
  std::vector<Window> rates;
  for (int w = 0; w < windows; ++w) {
    const std::uint64_t before = source.accepted;
    const auto start = Clock::now();
    const double cpu_start = ThreadCpuSeconds();
    const auto until = start + std::chrono::duration<double>(seconds);
    while (Clock::now() < until) dispatcher.Poll(std::chrono::milliseconds(10), source);
    const auto jobs = static_cast<double>(source.accepted - before);
    rates.push_back({jobs / std::chrono::duration<double>(Clock::now() - start).count(),
                     jobs / (ThreadCpuSeconds() - cpu_start)});
  }
  return rates;
}

constexpr char kBenchSweep[] = R"(
generations: 1000000
runs_per_treatment: 200
defaults { neat { population_size: 100 } }
treatment { name: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
)";

int Main(int argc, char** argv) {
  CLI::App app{"ribo-bench-dispatch: jobs per second one master sustains with no-op workers"};
  int workers = 1000;
  std::uint32_t credit = 2;
  int windows = 5;
  double seconds = 2.0;
  app.add_option("--workers", workers, "No-op workers (one socket each)")->capture_default_str();
  app.add_option("--credit", credit, "Credit of each worker")->capture_default_str();
  app.add_option("--windows", windows, "Measurement windows; the median is reported")
      ->capture_default_str();
  app.add_option("--seconds", seconds, "Length of a window")->capture_default_str();
  std::string sources = "both";
  app.add_option("--source", sources, "dispatcher (trivial source), core (sweep core) or both")
      ->check(CLI::IsMember({"dispatcher", "core", "both"}))
      ->capture_default_str();
  bool cache = false;
  app.add_flag("--cache", cache,
               "The sweep core with its cache: each genome decoded by the master, repeated "
               "patterns answered without a worker (as a sweep runs by default)");
  std::size_t decode_threads = 0;
  app.add_option("--decode-threads", decode_threads, "Decoding threads beside the master's loop")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  for (const bool full : {false, true}) {
    if (sources != "both" && (sources == "core") != full) continue;
    zmq::context_t context(1);
    DispatcherConfig config;
    config.sweep_id = "bench";
    config.epoch = 1;
    Dispatcher dispatcher(context, "tcp://127.0.0.1:*", config);
    std::atomic<bool> stop{false};
    std::thread swarm(Swarm, dispatcher.endpoint(), workers, credit, std::cref(stop));
    std::vector<Window> rates;
    std::uint64_t total_jobs = 0;
    if (full) {
      Result<SweepPlan> plan = ParseSweep(kBenchSweep, "bench");
      SweepOptions options;
      options.cache = cache;  // Without it every job goes to a worker.
      options.decode_threads = decode_threads;
      Result<SweepCore> core = SweepCore::Create(*plan, {}, options);
      CoreSource source(*core);
      const auto start = std::chrono::steady_clock::now();
      rates = Measure(dispatcher, source, workers, windows, seconds);
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      total_jobs = source.accepted;
      const SweepProgress progress = core->Progress();
      std::printf(
          "sweep core: %llu robots (%llu cache hits, %.0f%%) in %.1f s: %.0f robots/s wall\n",
          static_cast<unsigned long long>(progress.evaluations),
          static_cast<unsigned long long>(progress.cache_hits),
          progress.evaluations ? 100.0 * static_cast<double>(progress.cache_hits) /
                                     static_cast<double>(progress.evaluations)
                               : 0.0,
          elapsed, static_cast<double>(progress.evaluations) / elapsed);
    } else {
      EndlessSource source;
      rates = Measure(dispatcher, source, workers, windows, seconds);
      total_jobs = source.accepted;
    }
    stop = true;
    swarm.join();
    std::vector<double> wall;
    std::vector<double> cpu;
    for (const Window& w : rates) {
      wall.push_back(w.jobs_per_s);
      cpu.push_back(w.jobs_per_cpu_s);
    }
    std::printf(
        "%-22s %5d workers x credit %u: median %7.0f jobs/s wall, %7.0f jobs per master-thread "
        "CPU second (%.1f us/job); %llu jobs\n",
        full ? (cache ? "master, core with cache" : "master with sweep core") : "dispatcher alone",
        workers, credit, Median(wall), Median(cpu), 1e6 / Median(cpu),
        static_cast<unsigned long long>(total_jobs));
  }
  return 0;
}

}  // namespace
}  // namespace ribo

int main(int argc, char** argv) {
  return ribo::GuardedMain("ribo-bench-dispatch", &ribo::Main, argc, argv);
}
