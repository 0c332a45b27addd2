#pragma once
// GET /api/runs/{id}/events: a run's events as Server-Sent Events (docs/api.md "Search
// events"). Each SSE message is one batch: `id: <last seq>`, `event: batch`, `data: [...]`.
// The first message is a snapshot (unless a Last-Event-ID the log still holds lets the
// stream go on where it left off); then every later event in order, no gap, no duplicate.
// Batches go out every Limits::batch_interval while events are pending, at once when a
// step request completes, the run pauses or ends. The stream ends after `finished`, when
// the client goes away (seen within one batch interval) or when the server stops.
#include "http/big_reads.h"
#include "http/connection.h"
#include "http/run_manager.h"

#include <atomic>

namespace hexplan::http {

// Counts open streams against Limits::max_streams.
class StreamSlots {
public:
  explicit StreamSlots(int cap) : cap_(cap) {}
  bool try_acquire() {
    int n = open_.load();
    while (n < cap_)
      if (open_.compare_exchange_weak(n, n + 1)) return true;
    return false;
  }
  void release() { --open_; }
  int open() const { return open_.load(); }

private:
  const int cap_;
  std::atomic<int> open_{0};
};

// Answers the events request for `run`: 204 when Last-Event-ID is at or past the end of an
// ended run (an EventSource stops reconnecting), 503 when every slot is taken, else the
// stream.
// The snapshot counts against `reads` while it is written (503 busy when it would pass).
void serve_events(const httplib::Request& req, httplib::Response& res, std::shared_ptr<Run> run,
                  StreamSlots& slots, ReadBudget& reads, const HardenedServer& server, const Limits& limits);

}  // namespace hexplan::http
