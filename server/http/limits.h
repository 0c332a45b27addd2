#pragma once
// Every limit of the server in one place (docs/api.md "Limits" lists them). Tests may
// lower some of them; `hexplan serve` uses the defaults.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace hexplan::http {

struct Limits {
  // Requests
  std::size_t max_body_bytes = 1u << 20;  // bytes; larger bodies get 413
  std::size_t max_head_bytes = 64u << 10; // bytes of request line and headers together
  int max_json_depth = 32;                // nesting levels; deeper bodies get 400
  // A request (line, headers and body) must arrive within this time of its first byte.
  std::chrono::milliseconds request_deadline{5000};
  // After refusing a body unread: read and drop at most this much, this long, before the
  // close, so the client reads the refusal rather than a connection reset.
  std::size_t linger_bytes = 16u << 20;
  std::chrono::milliseconds linger_time{2000};
  int listen_backlog = 128;               // pending connections the kernel queues
  int max_threads = 48;                   // HTTP worker threads: streams + API + idle keep-alive
  int max_streams = 28;                   // open SSE streams; the next one gets 503 at once
  // Runs
  int max_active_runs = 4;           // runs not finished (running, paused, step mode); 5th: 429
  int max_finished_runs = 32;        // finished runs kept (oldest dropped first)
  std::chrono::seconds finished_ttl{30 * 60};  // finished runs are dropped after this
  std::chrono::seconds idle_ttl{10 * 60};      // a paused run untouched this long is cancelled
  int max_nodes = 2000000;           // cap on params.max_nodes
  double max_time_s = 300;           // s, cap on params.time_limit_s (also its default)
  // Cap on params.threads. With more than one thread an iteration of Sliding-MCTS is a
  // whole decision (N_Samp samples) and its tree is not streamed, so cancel, pause and
  // step would lose their one-iteration grain; runs share the machine instead.
  int max_run_threads = 1;
  int max_step_iterations = 10000;   // per POST /step
  std::uint64_t retained_tree_nodes = 4000000;  // tree nodes kept over all finished runs
  // Search-tree records held by reads in progress (snapshots, ?tree=1, tree pictures) at
  // once, 64 bytes a node: past it a read is 503 busy (see big_reads.h).
  std::size_t big_read_bytes = 512u << 20;
  int max_renders = 2;  // pictures rendered at once; the next is 503 busy at once
  // Events
  std::chrono::milliseconds batch_interval{50};  // SSE batches are flushed this often
  std::chrono::milliseconds progress_interval{200};  // `progress` events while running
  std::size_t log_events = 200000;           // events a run holds for Last-Event-ID resumes
  std::size_t log_bytes = 32u << 20;         // bytes of those events
  std::size_t finished_log_events = 5000;    // ... once the run has finished
  std::size_t finished_log_bytes = 4u << 20;
  std::size_t max_batch_bytes = 1u << 20;    // one SSE message carries at most this much
  std::chrono::seconds heartbeat{2};         // an idle stream sends a comment this often
  // A stream that has had no event to send for this long is closed (a paused run, say):
  // a client that never reads would otherwise hold its slot forever. An EventSource
  // reconnects by itself with Last-Event-ID and goes on with no gap.
  std::chrono::milliseconds stream_idle{60000};
  // Maps
  std::size_t max_user_maps = 1000;  // saved maps in the user maps folder
  std::size_t max_saved_runs = 200;  // ended runs kept on disk (maps folder/.runs), newest

  // Controls: how long pause and cancel wait for the iteration in progress to end before
  // answering 202 (the run then pauses, or ends cancelled, at that iteration's end).
  std::chrono::milliseconds control_wait{2000};

  // Tests only: called at named points of a run's life (run id, point), on the thread that
  // reaches them, so a test can make a race happen in a chosen order. Points: "resumed"
  // (resume() has set the run running, before it wakes the worker), "last_iteration" (the
  // worker's iteration ended the run, plan lock held, before the run is marked ended),
  // "tree_read" (a ?tree=1 answer holds its share of big_read_bytes, before it writes),
  // "render" (a picture holds a render slot, before it renders), "pause_waited" (a pause
  // request's wait for the iteration in progress is over, before its answer is taken).
  std::function<void(const std::string&, const char*)> test_hook;
};

}  // namespace hexplan::http
