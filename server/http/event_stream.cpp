#include "http/event_stream.h"

#include <cctype>

namespace hexplan::http {

namespace {

using Clock = std::chrono::steady_clock;

// A stream's position, and its slot (released when httplib drops the provider).
struct StreamState {
  StreamState(std::shared_ptr<Run> r, StreamSlots& s) : run(std::move(r)), slots(s) { run->stream_opened(); }
  ~StreamState() {
    run->stream_closed();
    slots.release();
  }
  StreamState(const StreamState&) = delete;
  StreamState& operator=(const StreamState&) = delete;

  std::shared_ptr<Run> run;
  StreamSlots& slots;
  // A snapshot being written: its parts, the writer of its nodes, its share of the budget.
  std::unique_ptr<Run::SnapshotParts> snap;
  std::unique_ptr<SnapshotNodesWriter> nodes;
  std::shared_ptr<ReadBudget::Ticket> ticket;
  std::uint64_t cursor = 0;  // the last seq the client has
  bool need_snapshot = true;
  bool first = true;
  Clock::time_point next_flush = Clock::now();
  Clock::time_point last_write = Clock::now();
  Clock::time_point last_event = Clock::now();  // the last snapshot or batch sent
};

// A decimal Last-Event-ID (header, or ?last_event_id= for clients that cannot set it).
bool last_event_id(const httplib::Request& req, std::uint64_t& out) {
  std::string v = req.get_header_value("Last-Event-ID");
  if (v.empty()) v = req.get_param_value("last_event_id");
  if (v.empty() || v.size() > 19) return false;
  for (char c : v)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  out = std::stoull(v);
  return true;
}

bool write(httplib::DataSink& sink, const std::string& s) { return sink.write(s.data(), s.size()); }

std::string message(std::uint64_t id, const std::string& events, bool first) {
  std::string m;
  m.reserve(events.size() + 64);
  if (first) m += "retry: 2000\n";  // EventSource reconnect delay, ms
  m += "id: " + std::to_string(id) + "\nevent: batch\ndata: [";
  m += events;
  m += "]\n\n";
  return m;
}

}  // namespace

void serve_events(const httplib::Request& req, httplib::Response& res, std::shared_ptr<Run> run, StreamSlots& slots,
                  ReadBudget& reads, const HardenedServer& server, const Limits& limits) {
  std::uint64_t resume_at = 0;
  const bool resume = last_event_id(req, resume_at);
  std::uint64_t final_seq = 0;
  if (resume && run->log().closed(&final_seq) && resume_at >= final_seq) {
    res.status = 204;  // the client has everything; tells an EventSource to stop reconnecting
    return;
  }
  if (!slots.try_acquire()) {
    res.set_header("Retry-After", "2");
    throw ApiError(503, "too_many_streams",
                   "all " + std::to_string(limits.max_streams) + " event streams are open; close one and retry");
  }
  auto st = std::make_shared<StreamState>(std::move(run), slots);
  st->run->touch();
  if (resume && resume_at <= st->run->log().last_seq()) {
    st->cursor = resume_at;
    st->need_snapshot = false;  // unless the log no longer holds what follows (Gap below)
  }
  if (st->need_snapshot) {
    st->ticket = reads.try_acquire(tree_read_bytes(st->run->tree_size()));
    if (!st->ticket) throw busy_error(res, "the snapshot of run " + st->run->id(), limits);
  }
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream", [st, &server, &limits, &reads](size_t, httplib::DataSink& sink) -> bool {
        try {
          const Connection* conn = current_connection();
          if (server.stopping() || (conn && conn->peer_gone())) return false;
          EventLog& log = st->run->log();
          if (st->need_snapshot && !st->snap) {
            // One SSE message, written in pieces: the head, the nodes (at most kPieceBytes
            // a write), the tail. Only the tree's compact records are held meanwhile.
            if (!st->ticket) st->ticket = reads.try_acquire(tree_read_bytes(st->run->tree_size()));
            if (!st->ticket) return false;  // a later snapshot (the stream fell behind): the client reconnects
            st->snap = std::make_unique<Run::SnapshotParts>(st->run->snapshot());
            st->ticket->grow_to(tree_read_bytes(st->snap->nodes->size()));
            st->nodes = std::make_unique<SnapshotNodesWriter>(st->snap->nodes);
            const std::string seq = std::to_string(st->snap->seq);
            std::string m = st->first ? "retry: 2000\n" : "";
            m += "id: " + seq + "\nevent: batch\ndata: [{\"seq\":" + seq + ",\"type\":\"snapshot\"," + st->snap->head;
            return write(sink, m);
          }
          if (st->snap) {
            std::string piece;
            if (st->nodes->next(piece)) return write(sink, piece);
            const std::string tail = st->snap->tail + "}]\n\n";
            st->cursor = st->snap->seq;
            st->snap.reset();
            st->nodes.reset();
            st->ticket.reset();  // before the last piece: the budget is free once the client has it
            if (!write(sink, tail)) return false;
            st->first = st->need_snapshot = false;
            st->last_write = st->last_event = Clock::now();
            st->next_flush = st->last_write + limits.batch_interval;
            return true;
          }
          std::uint64_t last_seq = 0;
          if (log.closed(&last_seq) && st->cursor >= last_seq) {
            sink.done();
            return true;
          }
          if (Clock::now() < st->next_flush) {
            log.wait(st->cursor, st->next_flush);
            if (server.stopping() || (conn && conn->peer_gone())) return false;
          }
          const auto now = Clock::now();
          std::string events;
          std::uint64_t last = 0;
          switch (log.read_after(st->cursor, limits.max_batch_bytes, events, last)) {
            case EventLog::Read::Gap:
              st->need_snapshot = true;  // fell behind what the log holds: start over
              return true;
            case EventLog::Read::Events:
              if (!write(sink, message(last, events, st->first))) return false;
              st->first = false;
              st->cursor = last;
              st->last_write = st->last_event = now;
              st->next_flush = now + limits.batch_interval;
              return true;
            case EventLog::Read::Nothing:
              if (now - st->last_event >= limits.stream_idle) return false;  // frees the slot
              if (now - st->last_write >= limits.heartbeat) {
                if (!write(sink, ":\n\n")) return false;  // a comment: keeps idle proxies and clients awake
                st->last_write = now;
              }
              st->next_flush = now + limits.batch_interval;
              return true;
          }
          return true;
        } catch (...) {
          return false;  // never let an exception out of a content provider
        }
      });
}

}  // namespace hexplan::http
