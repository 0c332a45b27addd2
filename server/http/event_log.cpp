#include "http/event_log.h"

namespace hexplan::http {

std::uint64_t EventLog::append(const char* type, const std::string& fields) {
  std::lock_guard<std::mutex> lock(mu_);
  const std::uint64_t seq = ++last_seq_;
  std::string j;
  j.reserve(32 + fields.size());
  j += "{\"seq\":";
  j += std::to_string(seq);
  j += ",\"type\":\"";
  j += type;
  j += '"';
  if (!fields.empty()) {
    j += ',';
    j += fields;
  }
  j += '}';
  bytes_ += j.size();
  entries_.push_back({seq, std::move(j)});
  trim_locked();
  return seq;
}

void EventLog::trim_locked() {
  // Keep at least the newest event, so a reader right behind it never sees a gap.
  while (entries_.size() > 1 && (entries_.size() > max_events_ || bytes_ > max_bytes_)) {
    bytes_ -= entries_.front().json.size();
    entries_.pop_front();
  }
}

std::uint64_t EventLog::last_seq() const {
  std::lock_guard<std::mutex> lock(mu_);
  return last_seq_;
}

void EventLog::flush_now() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    flush_seq_ = last_seq_;
  }
  cv_.notify_all();
}

void EventLog::close(std::uint64_t seq) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
    final_seq_ = seq;
    flush_seq_ = last_seq_;
  }
  cv_.notify_all();
}

bool EventLog::closed(std::uint64_t* final_seq) const {
  std::lock_guard<std::mutex> lock(mu_);
  if (final_seq) *final_seq = final_seq_;
  return closed_;
}

void EventLog::wake_all() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++wake_gen_;
  }
  cv_.notify_all();
}

void EventLog::shrink(std::size_t max_events, std::size_t max_bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  max_events_ = max_events;
  max_bytes_ = max_bytes;
  trim_locked();
}

EventLog::Read EventLog::read_after(std::uint64_t after, std::size_t max_bytes, std::string& out,
                                    std::uint64_t& last) const {
  std::lock_guard<std::mutex> lock(mu_);
  if (after >= last_seq_) return Read::Nothing;
  if (entries_.empty() || entries_.front().seq > after + 1) return Read::Gap;
  // Entries hold consecutive seqs, so the first wanted one is at a known index.
  std::size_t i = static_cast<std::size_t>(after + 1 - entries_.front().seq);
  out.clear();
  for (; i < entries_.size(); ++i) {
    if (!out.empty() && out.size() + entries_[i].json.size() > max_bytes) break;
    if (!out.empty()) out += ',';
    out += entries_[i].json;
    last = entries_[i].seq;
  }
  return Read::Events;
}

void EventLog::wait(std::uint64_t cursor, std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock<std::mutex> lock(mu_);
  const std::uint64_t gen = wake_gen_;
  cv_.wait_until(lock, deadline, [&] {
    return flush_seq_ > cursor || (closed_ && final_seq_ > cursor) || wake_gen_ != gen;
  });
}

}  // namespace hexplan::http
