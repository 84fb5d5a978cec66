// The bounded, least-recently-used outcome cache.
#include "master/sweep/outcome_cache.h"

namespace ribo {

const CachedOutcome* OutcomeCache::Find(const std::string& pattern) {
  const auto it = index_.find(pattern);
  if (it == index_.end()) return nullptr;
  entries_.splice(entries_.begin(), entries_, it->second);  // Iterators stay valid.
  return &it->second->second;
}

void OutcomeCache::Insert(const std::string& pattern, CachedOutcome outcome) {
  if (const auto it = index_.find(pattern); it != index_.end()) {
    it->second->second = std::move(outcome);
    entries_.splice(entries_.begin(), entries_, it->second);
    return;
  }
  if (index_.size() >= capacity_ && !entries_.empty()) {
    index_.erase(entries_.back().first);
    entries_.pop_back();
    ++evictions_;
  }
  entries_.emplace_front(pattern, std::move(outcome));
  index_.emplace(entries_.front().first, entries_.begin());
}

void OutcomeCache::EraseIf(const std::function<bool(const CachedOutcome&)>& drop) {
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (drop(it->second)) {
      index_.erase(it->first);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
}

void OutcomeCache::Release() {
  index_ = {};  // Assigning an empty map frees the buckets; clear() would keep them.
  entries_.clear();
}

}  // namespace ribo
