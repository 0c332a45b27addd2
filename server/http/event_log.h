#pragma once
// The event log of one run: every event the run's stream carries, numbered 1, 2, 3, ...
// (`seq`) and held as its serialized JSON object, so any number of streams read the same
// bytes. The log keeps the most recent events (bounded by count and bytes) for streams
// that fall behind and clients that reconnect with Last-Event-ID; a reader whose position
// is older than the oldest held event is told so and starts again from a snapshot.
//
// Appends happen on the thread that iterates the run while it holds the run's plan lock
// (so a snapshot taken under that lock matches last_seq() exactly). Readers only take the
// log's own mutex.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>

namespace hexplan::http {

class EventLog {
public:
  EventLog(std::size_t max_events, std::size_t max_bytes) : max_events_(max_events), max_bytes_(max_bytes) {}

  // Appends {"seq": N, "type": type, <fields>}, where `fields` is a JSON object's members
  // without braces ("" for none). Returns N.
  std::uint64_t append(const char* type, const std::string& fields);
  std::uint64_t last_seq() const;

  // Streams should send what they hold now (a step request completed, the run paused or
  // finished) instead of waiting for the next batch tick.
  void flush_now();
  // The run has ended: `seq` is its last event; nothing is appended after it.
  void close(std::uint64_t seq);
  bool closed(std::uint64_t* final_seq = nullptr) const;
  // Wakes every waiter (server stop).
  void wake_all();
  // Shrinks the bounds (a finished run keeps fewer events).
  void shrink(std::size_t max_events, std::size_t max_bytes);

  enum class Read { Events, Nothing, Gap };
  // The events after `after`, joined with ',' into `out` (at most ~max_bytes, at least one
  // event), and the seq of the last one in `last`. Gap when `after` is no longer held.
  Read read_after(std::uint64_t after, std::size_t max_bytes, std::string& out, std::uint64_t& last) const;

  // Waits until `deadline`, or earlier when a flush was requested for events after
  // `cursor`, the log closed past `cursor`, or wake_all() was called.
  void wait(std::uint64_t cursor, std::chrono::steady_clock::time_point deadline) const;

private:
  void trim_locked();

  struct Entry {
    std::uint64_t seq;
    std::string json;
  };
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  std::deque<Entry> entries_;
  std::size_t bytes_ = 0;
  std::size_t max_events_, max_bytes_;
  std::uint64_t last_seq_ = 0;
  std::uint64_t flush_seq_ = 0;  // flush at once up to here
  std::uint64_t wake_gen_ = 0;
  bool closed_ = false;
  std::uint64_t final_seq_ = 0;
};

}  // namespace hexplan::http
