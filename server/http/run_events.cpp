#include "http/run_events.h"

#include "gait/support_state.h"

#include <charconv>
#include <cmath>

namespace hexplan::http {

namespace {

void put(std::string& s, double v) { append_number(s, v); }
void put(std::string& s, std::uint64_t v) { append_number(s, v); }

json ids(const std::vector<std::uint32_t>& v) {
  json a = json::array();
  for (std::uint32_t n : v) a.push_back(n);
  return a;
}

json node_or_null(std::uint32_t n) { return n == kNoNode ? json(nullptr) : json(n); }

}  // namespace

void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_number(std::string& s, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

std::string json_members(const json& object) {
  std::string s = object.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() <= 2) return {};
  return s.substr(1, s.size() - 2);
}

std::string node_members(std::uint32_t id, std::uint32_t parent, std::uint32_t depth, LegMask support, double step,
                         double advance, double x, double y, std::uint32_t visits, double value) {
  std::string s;
  s.reserve(160);
  s += "\"id\":";
  put(s, std::uint64_t{id});
  s += ",\"parent\":";
  if (parent == kNoNode) s += "null";
  else put(s, std::uint64_t{parent});
  s += ",\"depth\":";
  put(s, std::uint64_t{depth});
  s += ",\"support\":\"";
  s += support_state_string(support);
  s += "\",\"step\":";
  put(s, step);
  s += ",\"advance\":";
  put(s, advance);
  s += ",\"x\":";
  put(s, x);
  s += ",\"y\":";
  put(s, y);
  s += ",\"visits\":";
  put(s, std::uint64_t{visits});
  s += ",\"value\":";
  put(s, value);
  return s;
}

json gait_row_json(int index, const StateRecord& s, LegMask broken) {
  return {{"index", index}, {"legs", io::gait_row_to_json(gait_row(s, broken))}};
}

json progress_json(const RunProgress& p, double elapsed_s) {
  return {{"iterations", p.iterations}, {"nodes", p.nodes},       {"tree_size", p.tree_size}, {"steps", p.steps},
          {"advance", p.advance},       {"frontier", p.frontier}, {"elapsed_s", elapsed_s}};
}

void RunEvents::on_event(SearchEvent&& e) {
  switch (e.kind) {
    case EventKind::NodeAdded: {
      const Vec2 pos = e.points.empty() ? Vec2::Zero() : e.points.front();
      log_.append("node_added", node_members(e.node, e.parent, e.depth, static_cast<LegMask>(e.action), e.step,
                                             e.advance, pos.x(), pos.y(), e.visits, e.value));
      return;
    }
    case EventKind::NodeUpdated: {
      if (!verbose_) {
        dirty_[e.node] = {e.visits, e.value};
        return;
      }
      std::string s = "\"id\":";
      put(s, std::uint64_t{e.node});
      s += ",\"visits\":";
      put(s, std::uint64_t{e.visits});
      s += ",\"value\":";
      put(s, e.value);
      log_.append("node_updated", s);
      return;
    }
    case EventKind::Selected:
      if (verbose_) {
        json ev = {{"path", ids(e.nodes)}, {"ucb", e.values}};
        if (!e.skipped.empty()) ev["skipped"] = ids(e.skipped);
        log("select", ev);
      }
      return;
    case EventKind::Expanded:
      if (verbose_) log("expand", {{"node", node_or_null(e.node)}, {"children", ids(e.nodes)}});
      return;
    case EventKind::Rollout:
      if (verbose_) {
        json pts = json::array();
        for (const Vec2& p : e.points) pts.push_back({p.x(), p.y()});
        log("rollout", {{"node", node_or_null(e.node)}, {"advance", e.value}, {"points", pts}});
      }
      return;
    case EventKind::BackedUp:
      if (verbose_) {
        json ev = {{"node", node_or_null(e.node)}, {"path", ids(e.nodes)}, {"values", e.values}, {"score", e.value}};
        if (!e.terms.empty()) ev["terms"] = e.terms;
        log("backup", ev);
      }
      return;
    case EventKind::MasterBranch:
      flush_updates();
      log("master_branch", {{"path", ids(e.nodes)}, {"reach", e.value}});
      return;
    case EventKind::RootSlid:
      flush_updates();
      log("root_slid", {{"root", node_or_null(e.node)}, {"old_root", node_or_null(e.parent)}});
      return;
    case EventKind::SearchReset:
      flush_updates();  // the updates belong to the tree being replaced
      log("search_reset", {{"root", node_or_null(e.node)}});
      return;
    case EventKind::StepCommitted: {
      flush_updates();
      json state = nullptr;
      json row = nullptr;
      if (run_) {
        const auto& committed = run_->committed();
        if (e.step_index >= 0 && static_cast<std::size_t>(e.step_index) < committed.size()) {
          const StateRecord rec = run_->record(committed[static_cast<std::size_t>(e.step_index)]);
          state = io::state_to_json(rec);
          row = gait_row_json(e.step_index, rec, broken_during(run_->request().schedule(), e.step_index));
        }
      }
      log("step_committed", {{"index", e.step_index}, {"node", node_or_null(e.node)}, {"state", state}});
      if (!row.is_null()) log("gait_row", row);
      return;
    }
    case EventKind::Finished:
      return;  // the run manager logs `finished` once the run has ended, whatever ended it
  }
}

void RunEvents::flush_updates() {
  for (const auto& [id, stats] : dirty_) {
    std::string s = "\"id\":";
    put(s, std::uint64_t{id});
    s += ",\"visits\":";
    put(s, std::uint64_t{stats.first});
    s += ",\"value\":";
    put(s, stats.second);
    log_.append("node_updated", s);
  }
  dirty_.clear();
}

void RunEvents::iteration(std::uint64_t count) { log("iteration", {{"iteration", count}}); }

void RunEvents::progress(const json& p) {
  // The progress object's fields, and the same object as `progress` (docs/api.md).
  json fields = p;
  fields["progress"] = p;
  log("progress", fields);
}

std::uint64_t RunEvents::finished(const std::string& status, const json& result) {
  return log_.append("finished", json_members({{"status", status}, {"result", result}}));
}

void RunEvents::error(const std::string& code, const std::string& message) {
  log("error", {{"code", code}, {"message", message}});
}

}  // namespace hexplan::http
