// The rules of verification and quarantine.
#include "master/cluster/verification.h"

#include <algorithm>
#include <cmath>

namespace ribo {
namespace {

// The outcome alone: the attempt and the time taken differ between honest workers.
std::string Outcome(const ::ribo::v1::EvaluationResult& result) {
  ::ribo::v1::EvaluationResult outcome = result;
  outcome.clear_attempt();
  outcome.clear_compute_time_s();
  return outcome.SerializeAsString();
}

}  // namespace

void Votes::Add(std::string worker, const ::ribo::v1::EvaluationResult& result) {
  answers_.push_back({std::move(worker), Outcome(result), result});
}

bool Votes::AnsweredBy(std::string_view worker) const {
  return std::any_of(answers_.begin(), answers_.end(),
                     [&](const Answer& answer) { return answer.worker == worker; });
}

bool Votes::Forget(std::string_view worker) {
  const auto kept = std::remove_if(answers_.begin(), answers_.end(),
                                   [&](const Answer& answer) { return answer.worker == worker; });
  if (kept == answers_.end()) return false;
  answers_.erase(kept, answers_.end());
  return true;
}

std::optional<Agreement> Votes::Agreed() const {
  const Answer* agreed = nullptr;
  for (std::size_t i = 0; i < answers_.size() && !agreed; ++i) {
    for (std::size_t j = i + 1; j < answers_.size(); ++j) {
      if (answers_[i].outcome == answers_[j].outcome) {
        agreed = &answers_[i];
        break;
      }
    }
  }
  if (!agreed) return std::nullopt;
  Agreement agreement{agreed->result, agreed->worker, {}};
  double seconds = 0.0;
  for (const Answer& answer : answers_) {
    if (answer.outcome != agreed->outcome) agreement.contradicted.push_back(answer.worker);
    if (std::isfinite(answer.result.compute_time_s())) seconds += answer.result.compute_time_s();
  }
  agreement.result.set_compute_time_s(seconds);
  return agreement;
}

std::size_t Votes::MoreWorkersNeeded() const {
  const std::size_t needed = answers_.size() < 2 ? 2 : answers_.size() + 1;
  return needed - answers_.size();
}

}  // namespace ribo
