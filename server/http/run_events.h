#pragma once
// The bridge from the planner's events to a run's event log: each SearchEvent becomes one
// JSON event of docs/api.md (a step_committed also gives a gait_row). In verbose mode
// (iterations of a step request) every event is logged; otherwise (a run going in the
// background) the per-iteration phases are dropped and node_updated events are coalesced
// per node until flush_updates(), so a long search does not flood its streams.
//
// Called on the thread that iterates the run, with the run's plan lock held.
#include "http/event_log.h"
#include "io/json_codec.h"
#include "plan/planner.h"

#include <map>
#include <string>

namespace hexplan::http {

using io::json;

// JSON helpers shared with snapshots (same bytes for the same node).
void append_number(std::string& s, double v);         // shortest round-trip; null when not finite
void append_number(std::string& s, std::uint64_t v);
std::string json_members(const json& object);  // {"a":1} -> "\"a\":1"
std::string node_members(std::uint32_t id, std::uint32_t parent, std::uint32_t depth, LegMask support, double step,
                         double advance, double x, double y, std::uint32_t visits, double value);
// {"index", "legs": six phase names of plan/gait_chart.h}: transition `index`, which ends in
// `s`, with `broken` the legs broken during it (broken_during).
json gait_row_json(int index, const StateRecord& s, LegMask broken);
json progress_json(const RunProgress& p, double elapsed_s);

class RunEvents final : public EventSink {
public:
  explicit RunEvents(EventLog& log) : log_(log) {}
  void attach(const PlanRun* run) { run_ = run; }
  void set_verbose(bool verbose) { verbose_ = verbose; }

  void on_event(SearchEvent&& e) override;
  // Logs the coalesced node_updated events (ascending node id).
  void flush_updates();

  // Events of the run manager.
  void iteration(std::uint64_t count);
  void progress(const json& progress);
  std::uint64_t finished(const std::string& status, const json& result);
  void error(const std::string& code, const std::string& message);

private:
  void log(const char* type, const json& fields) { log_.append(type, json_members(fields)); }

  EventLog& log_;
  const PlanRun* run_ = nullptr;
  bool verbose_ = false;
  std::map<std::uint32_t, std::pair<std::uint32_t, double>> dirty_;  // node -> visits, value
};

}  // namespace hexplan::http
