// Verification: how the answers of several workers to one job marked `verify` become its
// result, and whom they prove wrong. A job counts once two workers gave the same outcome (the
// result without its attempt and compute time, as bytes); a second answer unlike the first calls
// for a third. A worker whose answer differs from the agreed one was contradicted by two others:
// it is quarantined for the rest of the sweep and its answers still being counted are
// forgotten. Pure: no sockets, clock or logging.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ribo/v1/protocol.pb.h"

namespace ribo {

// What a quarantined worker is told, when quarantined and at every message after.
inline constexpr char kQuarantinedReason[] = "quarantined: other workers contradicted its results";

// The answer two workers gave to a job to verify.
struct Agreement {
  // As the first of them sent it, but for its compute time: the sum over every answer, which is
  // what the job cost.
  ::ribo::v1::EvaluationResult result;
  std::string worker;                     // The first of them.
  std::vector<std::string> contradicted;  // Workers whose answer differs, in the order they came.
};

// The answers to one job to verify, one per worker, in the order they came.
class Votes {
 public:
  // Adds `worker`'s answer. The dispatcher sends a job to verify to each worker once.
  void Add(std::string worker, const ::ribo::v1::EvaluationResult& result);
  bool AnsweredBy(std::string_view worker) const;
  // Forgets `worker`'s answer (it was quarantined); whether it had one.
  bool Forget(std::string_view worker);
  // Forgets every answer (two workers agreed on an impossible result).
  void Clear() { answers_.clear(); }
  std::size_t size() const { return answers_.size(); }

  // The outcome two workers gave, if two agree: the earliest answer that a later one matches.
  // None with two answers or more: they differ, and another worker must decide.
  std::optional<Agreement> Agreed() const;
  // How many more workers must answer before the job can count, if no two have agreed: two
  // answers in all, or after a disagreement one more than there are.
  std::size_t MoreWorkersNeeded() const;

 private:
  struct Answer {
    std::string worker;                   // Its routing id.
    std::string outcome;                  // The result without attempt and compute time.
    ::ribo::v1::EvaluationResult result;  // As sent.
  };
  std::vector<Answer> answers_;
};

// Jobs to verify that no connected worker may answer: every one of them has answered already.
// They go on the moment enough other workers join.
struct VerificationWait {
  std::size_t jobs = 0;          // Jobs waiting so.
  std::size_t more_workers = 0;  // Workers more that the neediest of them waits for.

  bool operator==(const VerificationWait&) const = default;
};

}  // namespace ribo
