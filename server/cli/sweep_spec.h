#pragma once
// A sweep spec (docs/sweep.md): maps, methods, planner seeds, fault sets, presets and a grid
// of parameter values, whose cross product is the sweep's runs. A run is named by its index in
// that product (mixed radix: maps slowest, then presets, parameter combinations, fault cases,
// methods, planner seeds fastest) and by a stable id, a hash of what it is, which does not
// depend on the order the spec lists things in. The runs are decoded from the index on demand:
// a spec of ten million runs holds no list of them.
#include "io/json_codec.h"
#include "plan/planner.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hexplan::cli {

// Limits of a spec (docs/sweep.md "Limits").
constexpr std::uint64_t kMaxSweepRuns = 100000000;  // runs in the cross product
constexpr std::size_t kMaxSweepMaps = 1000000;      // maps after families and random fields are expanded
constexpr std::size_t kMaxSweepAxis = 100000;       // items of any other axis (seeds, fault cases, ...)

// One map of the sweep, as the spec gives it.
struct SweepMap {
  enum class Kind { Named, File, Family, Random };
  Kind kind = Kind::Named;
  std::string key;        // unique in the spec: the map's name in every output
  std::string source;     // Named: the built-in name; File: the path (absolute); Family: the family
  std::uint64_t seed = 0; // Family: the terrain seed; Random: the field's seed
  int density = 0;        // Random: footholds in the paper's 12.5 m x 5 m field
  int map_index = 0;      // Random: 0-based index of the field within its density
  MapSpec load() const;   // the map itself (InputError when a file cannot be read)
};

// A fault set striking at a step (docs/model.md §7.3); no legs: the healthy robot.
struct SweepFault {
  LegMask legs = 0;
  int step = 0;
  std::string name() const;  // "none", "L3", "L1+L4", "L3@5"
};

// One run of the cross product.
struct SweepRun {
  std::uint64_t index = 0;
  const SweepMap* map = nullptr;
  std::string preset;
  std::vector<std::string> sets;  // the parameter combination, "name=value" (spec order of names)
  SweepFault fault;
  std::string method;
  std::uint64_t seed = 1;
  std::string params_text() const;  // "n_samp=500 c=1", "" without a grid
  std::string key() const;          // what the run is, in words: hashed into its id
  std::string id() const;           // 16 hex digits: fnv1a64_hex(key())
  // DIR/plans/'s file of the run: "<map>-<method>-<faults>-s<seed>[-<preset>][-<params>].json"
  // (the preset and parameters when the spec has several).
  std::string plan_file(bool with_preset, bool with_params) const;
};

struct SweepSpec {
  io::json source;       // the spec as read (key order normalised)
  std::filesystem::path base_dir;  // the folder relative map and robot paths start from
  std::string hash;      // 16 hex digits: fnv1a64_hex(source.dump())
  std::string name;
  std::vector<SweepMap> maps;
  std::vector<std::string> methods;
  std::vector<std::uint64_t> seeds;  // empty when seeds_from_map
  bool seeds_from_map = false;       // "seeds": "map": a run's planner seed is its map's seed (bench)
  std::vector<SweepFault> faults;
  std::vector<std::string> presets;
  std::vector<std::vector<std::string>> combos;  // parameter combinations; one empty one without a grid
  std::string robot = "elspider";
  double run_time_limit_s = 600;  // s, a run's time limit; the run is killed 5 s after it
  // "", "bench" (also write `hexplan bench`'s files), "faults" or "families" (`hexplan
  // faults`' files for built-in maps or for terrain families).
  std::string report;
  std::vector<std::uint64_t> fault_steps = {0};  // the steps the named fault sets strike at
  std::vector<std::string> fault_items;          // "faults" as the spec lists it
  // Save each run's plan in DIR/plans/ and check it from the saved file, as `hexplan check` does.
  bool save_plans = false;

  std::uint64_t run_count() const;
  SweepRun run(std::uint64_t index) const;
  // The run's request: its map, the robot, the preset with the combination applied (and the
  // time limit), the method, seed and fault schedule.
  PlanRequest request(const SweepRun& run, const MapSpec& map, const RobotGeometry& geometry) const;
};

// Reads and validates a spec; InputError naming the field ("maps[2].seeds", ...). Map file
// paths are relative to `base_dir` (the spec file's folder).
SweepSpec parse_sweep_spec(const io::json& spec, const std::filesystem::path& base_dir);
SweepSpec load_sweep_spec(const std::filesystem::path& file);

// The spec of a command that is a named spec (bench, faults): `--set name=value` items become
// the parameter grid (one value each; the last of a name wins, as `plan --set` does), and an
// error in a spec field is reported under the option it came from (`options`: spec field ->
// option, matched by prefix; an unlisted field becomes "--<field>").
SweepSpec parse_command_spec(io::json spec, const std::vector<std::string>& sets,
                             const std::vector<std::pair<std::string, std::string>>& options);

// FNV-1a 64 of the text, mixed by splitmix64's finaliser, as 16 hex digits.
std::string fnv1a64_hex(const std::string& text);

// "1-10", "1,3,5-7", a number or an array of numbers: sorted, each once, at most kMaxSweepAxis.
std::vector<std::uint64_t> parse_seed_list(const io::json& value, const std::string& field);

}  // namespace hexplan::cli
