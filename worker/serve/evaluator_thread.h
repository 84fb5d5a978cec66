// EvaluatorThread: the worker's one simulation thread. Jobs go in through a queue; encoded
// result envelopes come out on an inproc socket that the socket loop polls. One thread, so
// one robot at a time, as ODE's process-wide random state requires.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "ribo/v1/ribo.pb.h"

namespace ribo {

class EvaluatorThread {
 public:
  explicit EvaluatorThread(zmq::context_t& context);
  ~EvaluatorThread();  // Finishes the running job, drops the queue, joins.
  EvaluatorThread(const EvaluatorThread&) = delete;
  EvaluatorThread& operator=(const EvaluatorThread&) = delete;

  void Push(::ribo::v1::EvaluationJob job);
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
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace ribo
