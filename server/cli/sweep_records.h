#pragma once
// A sweep's records and its folder (docs/sweep.md "The folder"): DIR/sweep.json (the spec, its
// hash, the shard and the provenance of each session) and DIR/records.jsonl, one JSON line per
// run appended as the run ends, in one write(2) of the whole line. A kill at any moment loses
// at most the runs in flight; a line torn by a crash of the machine is the last one, and is
// dropped (and run again) on --resume.
#include "cli/sweep.h"
#include "cli/sweep_spec.h"
#include "plan/validate.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hexplan::cli {

// What one run came to. Map, method, seed etc. are those of spec.run(index).
struct SweepRecord {
  std::uint64_t index = 0;
  std::string id;
  std::string status;  // goal, stuck, budget, cancelled, timeout, crashed, refused
  std::string reason;
  std::string check;   // "valid", or "invalid: N violations, first at step K: ..." (hexplan check)
  bool reached_goal = false;
  double advance = 0, goal_distance = 0;  // m
  int steps = 0;
  double avg_step_length = 0, mean_margin = 0;  // m
  std::uint64_t nodes = 0, rollouts = 0, iterations = 0;
  double planning_time_s = 0, time_per_step_ms = 0;
  std::string plan;  // with "save_plans": the plan's file, relative to DIR; else ""
  // (planning time s, advance m) at the start and after each committed step; search methods only.
  std::vector<std::pair<double, double>> progress;
};

void fill_from_plan(SweepRecord& r, const Plan& plan, const std::vector<Violation>& violations);
SweepRecord failed_record(std::uint64_t index, const std::string& id, const std::string& status, const std::string& reason);
// A request the planner refused (std::invalid_argument: a leg set it cannot start with, ...).
SweepRecord refused_record(std::uint64_t index, const std::string& id, const std::string& reason);

io::json record_to_json(const SweepRecord& r, const SweepRun& run);
// Checks every field, and that the record is the spec's run at its index (same id): InputError.
SweepRecord record_from_json(const io::json& j, const SweepSpec& spec);

// DIR/records.jsonl, opened for appending.
class RecordLog {
public:
  RecordLog() = default;
  explicit RecordLog(const std::filesystem::path& file);
  ~RecordLog() { close(); }
  RecordLog(const RecordLog&) = delete;
  RecordLog& operator=(const RecordLog&) = delete;
  RecordLog(RecordLog&& o) noexcept : fd_(o.fd_), file_(std::move(o.file_)) { o.fd_ = -1; }
  RecordLog& operator=(RecordLog&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = o.fd_;
      file_ = std::move(o.file_);
      o.fd_ = -1;
    }
    return *this;
  }
  void append(const SweepRecord& r, const SweepRun& run);  // one write(2) of the line
  void close();

private:
  int fd_ = -1;
  std::filesystem::path file_;
};

// The records of a records.jsonl, in file order. A last line without its newline (torn) is
// dropped and, with `truncate_torn`, cut from the file; any other bad line is an InputError
// naming the file and the line.
std::vector<SweepRecord> read_records(const std::filesystem::path& file, const SweepSpec& spec, bool truncate_torn);

struct SweepFolder {
  io::json meta;                // sweep.json as written at the start
  std::vector<bool> recorded;   // by run index
  std::uint64_t recorded_before = 0;
  RecordLog log;
};

SweepFolder open_sweep_folder(const SweepSpec& spec, const SweepOptions& o);
void finish_sweep_folder(const SweepSpec& spec, const SweepOptions& o, SweepFolder& folder, std::uint64_t in_shard,
                         double wall_time_s, bool interrupted);

// The files of a sweep folder written from its records (sorted by index, each index once):
// outcomes.csv (the columns that are the same whatever machine ran the run), results.csv
// (those and the timings), summary.md, and with `ompl` the OMPL benchmark logs in ompl/;
// for report "bench" also `hexplan bench`'s runs.csv, summary.json, summary.md and figures.
void write_sweep_outputs(const SweepSpec& spec, const std::vector<SweepRecord>& records, const io::json& meta,
                         const std::filesystem::path& out, bool ompl, bool figures);

// `hexplan faults`' files (faults.csv/.md/.svg, or families.csv, families-summary.csv,
// families.md) from the records of a spec with report "faults" or "families" (cli/faults.cpp).
void write_faults_report(const SweepSpec& spec, const std::vector<SweepRecord>& records, const std::filesystem::path& out);

// hexplan merge: exit code 0 when the merged folder holds every run of the spec, 1 when runs
// are missing (they are named; the folder is written all the same).
int merge_sweep_folders(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out, bool ompl,
                        bool figures, const std::vector<std::string>& command_line);

}  // namespace hexplan::cli
