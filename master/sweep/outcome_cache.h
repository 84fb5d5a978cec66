// OutcomeCache: the outcomes of fold patterns already evaluated, for one treatment, bounded:
// when full, the pattern used least recently goes. Evaluations are deterministic, so a pattern
// evaluated again gives the same outcome and what the cache keeps changes no result, only how
// many robots are simulated.
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "master/sweep/run_driver.h"

namespace ribo {

// A cached outcome, with the worker it rests on when no other confirmed it (empty if one did).
// The outcome's fold pattern is left empty: it is the key.
struct CachedOutcome {
  JobOutcome outcome;
  std::string unverified_worker;
};

class OutcomeCache {
 public:
  // REQUIRES: capacity > 0.
  explicit OutcomeCache(std::size_t capacity) : capacity_(capacity) {}

  // The outcome of `pattern`, now the most recently used, or nullptr.
  const CachedOutcome* Find(const std::string& pattern);
  // Adds or replaces `pattern`'s outcome, evicting the least recently used entry when full.
  void Insert(const std::string& pattern, CachedOutcome outcome);
  // Removes every entry `drop` is true of.
  void EraseIf(const std::function<bool(const CachedOutcome&)>& drop);
  // Removes every entry and gives its memory back (the counts stay).
  void Release();

  std::size_t size() const { return index_.size(); }
  std::uint64_t evictions() const { return evictions_; }

 private:
  using Entry = std::pair<std::string, CachedOutcome>;
  std::size_t capacity_;
  std::list<Entry> entries_;  // Most recently used first.
  std::unordered_map<std::string_view, std::list<Entry>::iterator> index_;  // Keys: in entries_.
  std::uint64_t evictions_ = 0;
};

}  // namespace ribo
