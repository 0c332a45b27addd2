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
  int max_threads = 48;                   // HTTP worker threads: streams + API requests
  int max_streams = 28;                   // open SSE streams; the next one gets 503 at once
  // Connections. One event loop reads every request's head and body; a worker sees a
  // connection only once its request is complete (connection_loop.h), so idle and slow
  // clients hold no thread. Open connections at most: past it a new one closes a lingering
  // one, else the one idle the longest, else the request that began the earliest. Also at
  // most the descriptor limit (RLIMIT_NOFILE, raised to its hard limit at start) less 256.
  std::size_t max_connections = 2048;
  std::chrono::milliseconds keep_alive_timeout{2000};  // an idle keep-alive connection is closed
  std::chrono::milliseconds read_timeout{2000};  // a request with no new byte this long is closed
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
  // Memory (docs/api.md "Large reads and memory"; server/http/memory.h). Costs are RSS as
  // measured with scripts/mem-probe and /proc/self/status, rounded up; the bounds below are
  // expressed in them, so the server's memory is bounded by the documented sum.
  //  - A node of a search still running: its TreeNode (128 B) plus its share of the untried
  //    successors of partly expanded nodes (measured 850-1100 B a node: Sliding-MCTS on
  //    random-300 and bricks, Standard MCTS on random-300; Tree::bytes(), reported as
  //    RunProgress::tree_bytes, agrees with the RSS to within 10%).
  std::size_t live_tree_node_bytes = 1280;
  //  - A node of an ended run's kept tree: the untried successors are dropped when a run
  //    ends (PlanRun::release_search_memory), leaving the TreeNode (measured 180 B).
  std::size_t kept_tree_node_bytes = 192;
  //  - The search trees of active runs, counted as params.max_nodes x live_tree_node_bytes
  //    each when the run is created (gaits count 0): a run that would pass it gets 429. The
  //    default fits max_active_runs runs at the default max_nodes (4 x 1,000,000 nodes).
  std::uint64_t live_tree_bytes = std::uint64_t{5} << 30;
  // Bytes held by reads in progress (snapshots, ?tree=1, pictures) at once: a read that
  // would pass it is 503 busy (big_reads.h), a read alone is always served. A snapshot or
  // ?tree=1 holds 64 B a node (the records) plus two 256 KiB pieces; a picture holds
  // picture_bytes() (memory.h): for view=tree, 64 B + picture_node_bytes +
  // picture_node_bytes_per_scale x scale a node (scale = sqrt(w h / (1280 x 800)) in
  // [0.5, 4]; measured 1.05 KiB at 512x512, 1.8 KiB at 2048x2048, 2.6 KiB at 4096x4096),
  // and for every view picture_pixel_bytes a pixel (multisampled up to 2048x2048; measured
  // about 60 B) or picture_large_pixel_bytes above (measured about 25 B).
  std::size_t big_read_bytes = 512u << 20;
  std::size_t picture_node_bytes = 1024;
  std::size_t picture_node_bytes_per_scale = 512;
  std::size_t picture_pixel_bytes = 72;
  std::size_t picture_large_pixel_bytes = 32;
  // A picture whose picture_bytes() pass this is refused with 422 (a smaller size, or a
  // smaller tree, fits): so one picture alone never holds more.
  std::size_t max_picture_bytes = std::size_t{1} << 30;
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
