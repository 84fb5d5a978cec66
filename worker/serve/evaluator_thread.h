// EvaluatorThread: the worker's one simulation thread. Jobs go in through a queue; encoded
// result envelopes come out on an inproc socket that the socket loop polls. One thread, so
// one robot at a time, as ODE's process-wide random state requires. The queue holds at most
// `capacity` jobs: a master never sends more than the credit, so more are dropped.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "ribo/v1/ribo.pb.h"

namespace ribo {

// Test-only misbehaviour, for measuring how a sweep copes with stragglers: results unchanged,
// only late or never.
struct StragglerTest {
  double slowdown = 1.0;  // Each result waits (slowdown - 1) times its evaluation's time first.
  bool stall = false;     // Results are never sent; jobs are taken and held.
};

class EvaluatorThread {
 public:
  EvaluatorThread(zmq::context_t& context, std::size_t capacity, StragglerTest straggler = {});
  // Abandons the running job (within a simulation step), drops the queue, joins.
  ~EvaluatorThread();
  EvaluatorThread(const EvaluatorThread&) = delete;
  EvaluatorThread& operator=(const EvaluatorThread&) = delete;

  // Queues a job; false (and the job dropped) when `capacity` jobs are already queued.
  bool Push(::ribo::v1::EvaluationJob job);
  // Drops queued jobs (not the one running). Returns how many were dropped.
  std::size_t ClearQueue();

  // The socket loop's end of the result channel: each message is an encoded Envelope.
  zmq::socket_t& results() { return results_; }

 private:
  void Loop(const std::string& address);

  zmq::context_t& context_;
  zmq::socket_t results_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<::ribo::v1::EvaluationJob> queue_;
  std::size_t capacity_;
  StragglerTest straggler_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace ribo
