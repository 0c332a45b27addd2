#include "cli/sweep_records.h"

#include "cli/provenance.h"
#include "io/files.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <map>
#include <sys/stat.h>
#include <unistd.h>

namespace hexplan::cli {

namespace {

using io::InputError;
using io::json;
namespace fs = std::filesystem;

constexpr const char* kFolderFormat = "hexplan.sweep/1";

std::string check_summary(const std::vector<Violation>& violations) {
  if (violations.empty()) return "valid";
  const Violation& v = violations.front();
  return "invalid: " + std::to_string(violations.size()) + " violations, first at step " + std::to_string(v.step) +
         (v.leg >= 0 ? ", leg L" + std::to_string(v.leg + 1) : std::string()) + ": " + v.message;
}

const json& need(const json& j, const char* key, const std::string& what) {
  if (!j.contains(key)) throw InputError(what, std::string("has no field \"") + key + "\"");
  return j.at(key);
}
std::string need_string(const json& j, const char* key, const std::string& what) {
  const json& v = need(j, key, what);
  if (!v.is_string()) throw InputError(what, std::string("field \"") + key + "\" must be a string");
  return v.get<std::string>();
}
double need_number(const json& j, const char* key, const std::string& what) {
  const json& v = need(j, key, what);
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw InputError(what, std::string("field \"") + key + "\" must be a finite number");
  return v.get<double>();
}
std::uint64_t need_count(const json& j, const char* key, const std::string& what) {
  const json& v = need(j, key, what);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
    throw InputError(what, std::string("field \"") + key + "\" must be a whole number >= 0");
  return v.get<std::uint64_t>();
}

// The sweep.json of a folder, or a null json when there is none.
json read_meta(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  if (!fs::exists(file)) return nullptr;
  json meta = io::parse_json(io::read_file(file), file.string());
  if (!meta.is_object() || !meta.contains("format") || meta["format"] != kFolderFormat)
    throw InputError(file.string(), std::string("is not a sweep folder's record (format \"") + kFolderFormat + "\")");
  for (const char* k : {"spec", "spec_hash", "spec_dir", "hexplan_version", "commit", "shard", "sessions"})
    if (!meta.contains(k)) throw InputError(file.string(), std::string("has no field \"") + k + "\"");
  return meta;
}

std::string shard_text(const SweepOptions& o) { return std::to_string(o.shard) + "/" + std::to_string(o.shards); }

// The version and commit a folder was made with must be this build's: a sweep's results come
// from one version (docs/sweep.md).
void check_same_build(const json& meta, const std::string& where) {
  const std::string v = meta["hexplan_version"].get<std::string>(), c = meta["commit"].get<std::string>();
  if (v != hexplan_version() || c != hexplan_commit())
    throw InputError(where, "was made by hexplan " + v + " (commit " + c + "); this is hexplan " + hexplan_version() +
                                " (commit " + hexplan_commit() + "): a sweep's runs come from one version. Finish it "
                                "with that build, or start another --out");
}

}  // namespace

void fill_from_plan(SweepRecord& r, const Plan& plan, const std::vector<Violation>& violations) {
  const PlanResult& res = plan.result;
  r.status = res.stop == StopReason::TimeLimit ? "timeout" : status_name(res.status);
  r.reason = res.reason;
  r.check = check_summary(violations);
  r.reached_goal = res.reached_goal;
  r.advance = res.advance;
  r.goal_distance = (plan.map.goal - plan.map.start).norm();
  r.steps = res.steps;
  r.avg_step_length = res.avg_step_length;
  r.mean_margin = res.mean_margin;
  r.nodes = res.nodes;
  r.rollouts = res.rollouts;
  r.iterations = res.iterations;
  r.planning_time_s = res.planning_time_s;
  r.time_per_step_ms = res.time_per_step_ms;
}

SweepRecord failed_record(std::uint64_t index, const std::string& id, const std::string& status, const std::string& reason) {
  SweepRecord r;
  r.index = index;
  r.id = id;
  r.status = status;
  r.reason = reason;
  r.check = "none: no plan";
  return r;
}

SweepRecord refused_record(std::uint64_t index, const std::string& id, const std::string& reason) {
  return failed_record(index, id, "refused", reason);
}

json record_to_json(const SweepRecord& r, const SweepRun& run) {
  json progress = json::array();
  for (const auto& [t, a] : r.progress) progress.push_back({t, a});
  return {{"index", r.index},
          {"id", r.id},
          {"map", run.map->key},
          {"method", run.method},
          {"seed", run.seed},
          {"preset", run.preset},
          {"params", run.params_text()},
          {"faults", run.fault.name()},
          {"status", r.status},
          {"reason", r.reason},
          {"check", r.check},
          {"reached_goal", r.reached_goal},
          {"advance", r.advance},
          {"goal_distance", r.goal_distance},
          {"steps", r.steps},
          {"avg_step_length", r.avg_step_length},
          {"mean_margin", r.mean_margin},
          {"nodes", r.nodes},
          {"rollouts", r.rollouts},
          {"iterations", r.iterations},
          {"planning_time_s", r.planning_time_s},
          {"time_per_step_ms", r.time_per_step_ms},
          {"plan", r.plan},
          {"progress", progress}};
}

SweepRecord record_from_json(const json& j, const SweepSpec& spec) {
  const std::string what = "record";
  if (!j.is_object()) throw InputError(what, "must be a JSON object");
  SweepRecord r;
  r.index = need_count(j, "index", what);
  r.id = need_string(j, "id", what);
  if (r.index >= spec.run_count())
    throw InputError(what, "index " + std::to_string(r.index) + " is past the spec's last run (" + std::to_string(spec.run_count()) + " runs)");
  const std::string expected = spec.run(r.index).id();
  if (r.id != expected)
    throw InputError(what, "run " + std::to_string(r.index) + " has id " + r.id + " where the spec's run " +
                               std::to_string(r.index) + " is " + expected + ": a record of another spec");
  r.status = need_string(j, "status", what);
  static const std::vector<std::string> statuses = {"goal", "stuck", "budget", "cancelled", "running", "timeout", "crashed", "refused"};
  if (std::find(statuses.begin(), statuses.end(), r.status) == statuses.end())
    throw InputError(what, "run " + std::to_string(r.index) + " has unknown status \"" + r.status + "\"");
  r.reason = need_string(j, "reason", what);
  r.check = need_string(j, "check", what);
  const json& goal = need(j, "reached_goal", what);
  if (!goal.is_boolean()) throw InputError(what, "field \"reached_goal\" must be true or false");
  r.reached_goal = goal.get<bool>();
  r.advance = need_number(j, "advance", what);
  r.goal_distance = need_number(j, "goal_distance", what);
  const std::uint64_t steps = need_count(j, "steps", what);
  if (steps > 1000000000ULL) throw InputError(what, "field \"steps\" is out of range");
  r.steps = static_cast<int>(steps);
  r.avg_step_length = need_number(j, "avg_step_length", what);
  r.mean_margin = need_number(j, "mean_margin", what);
  r.nodes = need_count(j, "nodes", what);
  r.rollouts = need_count(j, "rollouts", what);
  r.iterations = need_count(j, "iterations", what);
  r.planning_time_s = need_number(j, "planning_time_s", what);
  r.time_per_step_ms = need_number(j, "time_per_step_ms", what);
  r.plan = need_string(j, "plan", what);
  if (!r.plan.empty() && r.plan != spec.run(r.index).plan_file(spec.presets.size() > 1, spec.combos.size() > 1))
    throw InputError(what, "run " + std::to_string(r.index) + "'s plan file \"" + r.plan + "\" is not the run's");
  const json& progress = need(j, "progress", what);
  if (!progress.is_array()) throw InputError(what, "field \"progress\" must be an array of [time, advance]");
  for (const json& p : progress) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() || !std::isfinite(p[0].get<double>()) ||
        !std::isfinite(p[1].get<double>()))
      throw InputError(what, "field \"progress\" must be an array of [time, advance]");
    r.progress.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  return r;
}

RecordLog::RecordLog(const fs::path& file) : file_(file) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
}

void RecordLog::append(const SweepRecord& r, const SweepRun& run) {
  const std::string line = record_to_json(r, run).dump() + "\n";
  // One write(2) of the whole line (O_APPEND): another process killed at any moment leaves
  // either the whole line or none of it; only the machine's crash can tear it.
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size()))
    throw std::runtime_error("cannot append to " + file_.string() + ": " + (n < 0 ? std::strerror(errno) : "short write"));
}

void RecordLog::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::vector<SweepRecord> read_records(const fs::path& file, const SweepSpec& spec, bool truncate_torn) {
  std::vector<SweepRecord> out;
  if (!fs::exists(file)) return out;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line_no;
    if (end == std::string::npos) {  // torn: the machine stopped mid-write
      std::fprintf(stderr, "hexplan: %s: line %zu is incomplete (a record torn by a crash); it is dropped and its run "
                   "will run again\n", file.string().c_str(), line_no);
      if (truncate_torn) fs::resize_file(file, pos);
      break;
    }
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    try {
      out.push_back(record_from_json(io::parse_json(line, "record"), spec));
    } catch (const InputError& e) {
      throw InputError(file.string() + " line " + std::to_string(line_no), e.message());
    }
  }
  return out;
}

SweepFolder open_sweep_folder(const SweepSpec& spec, const SweepOptions& o) {
  SweepFolder f;
  fs::create_directories(o.out);
  const fs::path records = o.out / "records.jsonl";
  json meta = read_meta(o.out);
  if (meta.is_null() && fs::exists(records) && !o.replace)
    throw InputError(o.out.string(), "holds records.jsonl but no sweep.json: not a sweep folder this command made");
  if (!meta.is_null() && !o.replace) {
    if (meta["spec_hash"] != spec.hash)
      throw InputError(o.out.string(), "holds a sweep of another spec (\"" + meta["spec"].value("name", std::string("?")) +
                                           "\", hash " + meta["spec_hash"].get<std::string>() + "; this spec's hash is " + spec.hash +
                                           "): use another --out");
    if (meta["shard"] != shard_text(o))
      throw InputError(o.out.string(), "holds shard " + meta["shard"].get<std::string>() + " of this spec; this is shard " + shard_text(o));
    check_same_build(meta, o.out.string());
  }
  std::vector<SweepRecord> earlier;
  if (o.replace) {
    fs::remove(records);
    meta = nullptr;
  } else {
    earlier = read_records(records, spec, o.resume);
    if (!earlier.empty() && !o.resume)
      throw InputError(o.out.string(), "already records " + std::to_string(earlier.size()) +
                                           " runs of this spec: add --resume to finish it, or use another --out");
  }
  f.recorded.assign(spec.run_count(), false);
  for (const SweepRecord& r : earlier) f.recorded[r.index] = true;
  f.recorded_before = earlier.size();

  if (meta.is_null()) {
    meta = {{"format", kFolderFormat},
            {"spec", spec.source},
            {"spec_hash", spec.hash},
            {"spec_dir", fs::absolute(spec.base_dir).lexically_normal().string()},
            {"hexplan_version", hexplan_version()},
            {"commit", hexplan_commit()},
            {"shard", shard_text(o)},
            {"sessions", json::array()}};
  }
  json session = provenance(o.command_line);
  session["jobs"] = o.jobs;
  session["runs_recorded_before"] = f.recorded_before;
  meta["sessions"].push_back(session);
  meta["state"] = "running";
  io::write_file_atomic(o.out / "sweep.json", meta.dump(1) + "\n");
  f.meta = meta;
  f.log = RecordLog(records);
  return f;
}

namespace {

// Writes the outputs from `records` (any order; the first of an index wins) and returns the
// counts for sweep.json.
json write_from_records(const SweepSpec& spec, std::vector<SweepRecord> records, const json& prov, const fs::path& out,
                        bool ompl, bool figures) {
  std::stable_sort(records.begin(), records.end(), [](const SweepRecord& a, const SweepRecord& b) { return a.index < b.index; });
  records.erase(std::unique(records.begin(), records.end(),
                            [](const SweepRecord& a, const SweepRecord& b) { return a.index == b.index; }),
                records.end());
  write_sweep_outputs(spec, records, prov, out, ompl, figures);
  return {{"recorded", records.size()}};
}

}  // namespace

void finish_sweep_folder(const SweepSpec& spec, const SweepOptions& o, SweepFolder& folder, std::uint64_t in_shard,
                         double wall_time_s, bool interrupted) {
  std::vector<SweepRecord> records = read_records(o.out / "records.jsonl", spec, false);
  const std::uint64_t recorded = records.size();
  json& session = folder.meta["sessions"].back();
  session["wall_time_s"] = wall_time_s;
  session["runs_recorded"] = recorded - folder.recorded_before;
  session["interrupted"] = interrupted;
  folder.meta["runs_in_spec"] = spec.run_count();
  folder.meta["runs_in_shard"] = in_shard;
  folder.meta["runs_recorded"] = recorded;
  folder.meta["state"] = recorded == in_shard ? "complete" : interrupted ? "interrupted" : "incomplete";
  write_from_records(spec, std::move(records), folder.meta, o.out, o.ompl, o.figures);
  io::write_file_atomic(o.out / "sweep.json", folder.meta.dump(1) + "\n");
  std::fprintf(stderr, "%s: %llu of the %llu runs of shard %s recorded in %s%s\n", o.tool.c_str(),
               static_cast<unsigned long long>(recorded), static_cast<unsigned long long>(in_shard), shard_text(o).c_str(),
               o.out.string().c_str(),
               interrupted ? " (interrupted: the runs in flight are not recorded; --resume finishes the shard)" : "");
}

int merge_sweep_folders(const std::vector<fs::path>& dirs, const fs::path& out, bool ompl, bool figures,
                        const std::vector<std::string>& command_line) {
  json first;
  SweepSpec spec;
  json merged_from = json::array();
  std::vector<SweepRecord> all;
  std::vector<std::string> origin;  // the folder of each record of `all`
  for (const fs::path& dir : dirs) {
    if (fs::exists(out) && fs::exists(dir) && fs::equivalent(dir, out))
      throw InputError(out.string(), "is also one of the folders merged: give another --out");
    const json meta = read_meta(dir);
    if (meta.is_null()) throw InputError(dir.string(), "is not a sweep folder (it has no sweep.json)");
    if (first.is_null()) {
      first = meta;
      spec = parse_sweep_spec(meta["spec"], meta["spec_dir"].get<std::string>());
      if (spec.hash != meta["spec_hash"]) throw InputError(dir.string(), "sweep.json's spec does not have the hash it records");
    } else {
      if (meta["spec_hash"] != first["spec_hash"])
        throw InputError(dir.string(), "is a sweep of another spec (\"" + meta["spec"].value("name", std::string("?")) + "\", hash " +
                                           meta["spec_hash"].get<std::string>() + ") than " + dirs.front().string() + " (\"" +
                                           spec.name + "\", hash " + spec.hash + ")");
      if (meta["hexplan_version"] != first["hexplan_version"] || meta["commit"] != first["commit"])
        throw InputError(dir.string(), "was made by hexplan " + meta["hexplan_version"].get<std::string>() + " (commit " +
                                           meta["commit"].get<std::string>() + "), " + dirs.front().string() + " by hexplan " +
                                           first["hexplan_version"].get<std::string>() + " (commit " +
                                           first["commit"].get<std::string>() + "): a merged sweep comes from one version");
    }
    std::vector<SweepRecord> records = read_records(dir / "records.jsonl", spec, false);
    merged_from.push_back({{"folder", fs::absolute(dir).lexically_normal().string()},
                           {"shard", meta["shard"]},
                           {"runs_recorded", records.size()},
                           {"sessions", meta["sessions"]}});
    for (SweepRecord& r : records) {
      all.push_back(std::move(r));
      origin.push_back(dir.string());
    }
  }
  if (fs::exists(out / "sweep.json")) {
    const json meta = read_meta(out);
    if (!meta.contains("merged_from"))
      throw InputError(out.string(), "holds a sweep that is not a merge: give another --out");
  }

  // Duplicates: the first folder's record is kept; each one is named.
  std::vector<std::size_t> first_of(spec.run_count(), SIZE_MAX);
  std::vector<SweepRecord> kept;
  std::size_t duplicated = 0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const SweepRecord& r = all[k];
    if (first_of[r.index] == SIZE_MAX) {
      first_of[r.index] = k;
      kept.push_back(r);
      continue;
    }
    const SweepRecord& a = all[first_of[r.index]];
    const bool same = a.status == r.status && a.advance == r.advance && a.steps == r.steps && a.reached_goal == r.reached_goal;
    if (duplicated++ < 20) {
      const SweepRun run = spec.run(r.index);
      std::fprintf(stderr, "merge: run %llu (%s, %s) is in %s and again in %s%s; the first is kept\n",
                   static_cast<unsigned long long>(r.index), r.id.c_str(), run.key().c_str(), origin[first_of[r.index]].c_str(),
                   origin[k].c_str(), same ? "" : ", with another outcome");
    }
  }
  if (duplicated > 20) std::fprintf(stderr, "merge: ... %zu duplicated runs in all\n", duplicated);
  std::uint64_t missing = 0;
  for (std::uint64_t i = 0; i < spec.run_count(); ++i)
    if (first_of[i] == SIZE_MAX && missing++ < 20)
      std::fprintf(stderr, "merge: run %llu (%s, %s) is in none of the folders\n", static_cast<unsigned long long>(i),
                   spec.run(i).id().c_str(), spec.run(i).key().c_str());
  if (missing > 20) std::fprintf(stderr, "merge: ... %llu missing runs in all\n", static_cast<unsigned long long>(missing));

  fs::create_directories(out);
  // Saved plans come along (the faults reports read them back).
  for (const SweepRecord& r : kept)
    if (!r.plan.empty()) {
      const fs::path from = fs::path(origin[first_of[r.index]]) / r.plan;
      fs::create_directories((out / r.plan).parent_path());
      if (!fs::exists(from)) throw InputError(from.string(), "is missing: run " + std::to_string(r.index) + " records it as its plan");
      fs::copy_file(from, out / r.plan, fs::copy_options::overwrite_existing);
    }
  json meta = {{"format", kFolderFormat},
               {"spec", first["spec"]},
               {"spec_hash", first["spec_hash"]},
               {"spec_dir", first["spec_dir"]},
               {"hexplan_version", first["hexplan_version"]},
               {"commit", first["commit"]},
               {"shard", "1/1"},
               {"sessions", json::array({provenance(command_line)})},
               {"merged_from", merged_from},
               {"runs_in_spec", spec.run_count()},
               {"runs_in_shard", spec.run_count()},
               {"runs_recorded", kept.size()},
               {"runs_missing", missing},
               {"runs_duplicated", duplicated},
               {"state", missing == 0 ? "complete" : "incomplete"}};
  // The merged records, in index order, so the folder is itself a sweep folder (it can be
  // merged again, or --resume'd by a build of the same version to run what is missing).
  std::sort(kept.begin(), kept.end(), [](const SweepRecord& a, const SweepRecord& b) { return a.index < b.index; });
  std::string lines;
  for (const SweepRecord& r : kept) lines += record_to_json(r, spec.run(r.index)).dump() + "\n";
  io::write_file_atomic(out / "records.jsonl", lines);
  write_from_records(spec, kept, meta, out, ompl, figures);
  io::write_file_atomic(out / "sweep.json", meta.dump(1) + "\n");
  std::fprintf(stderr, "merge: %zu folders, %zu of the %llu runs of \"%s\" in %s%s\n", dirs.size(), kept.size(),
               static_cast<unsigned long long>(spec.run_count()), spec.name.c_str(), out.string().c_str(),
               missing ? " (incomplete: the missing runs are named above)" : "");
  return missing == 0 ? 0 : 1;
}

}  // namespace hexplan::cli
