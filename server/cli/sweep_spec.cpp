#include "cli/sweep_spec.h"

#include "cli/args.h"
#include "cli/bench_report.h"
#include "io/files.h"
#include "terrain/families.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace hexplan::cli {

namespace {

using io::InputError;
using io::json;

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

std::string number_text(std::uint64_t v) { return std::to_string(v); }

// "A", "A-B", "A,B,C-D" (whole numbers in [0, 2^63)).
std::vector<std::uint64_t> parse_range_text(const std::string& text, const std::string& field) {
  const auto number = [&](const std::string& t) -> std::uint64_t {
    if (t.empty() || t.size() > 18 || t.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(field, "expects whole numbers or ranges A-B separated by commas, got \"" + text + "\"");
    return std::stoull(t);
  };
  std::set<std::uint64_t> out;
  const std::vector<std::string> items = split_list(text);
  if (items.empty()) throw InputError(field, "names no number");
  for (const std::string& item : items) {
    const auto dash = item.find('-');
    const std::uint64_t a = number(item.substr(0, dash));
    const std::uint64_t b = dash == std::string::npos ? a : number(item.substr(dash + 1));
    if (b < a) throw InputError(field, "range \"" + item + "\" ends before it starts");
    if (b - a >= kMaxSweepAxis || out.size() + (b - a + 1) > kMaxSweepAxis)
      throw InputError(field, "lists more than " + number_text(kMaxSweepAxis) + " numbers");
    for (std::uint64_t k = a; k <= b; ++k) out.insert(k);
  }
  return {out.begin(), out.end()};
}

std::vector<std::string> string_list(const json& v, const std::string& field, bool allow_one = true) {
  std::vector<std::string> out;
  if (v.is_string() && allow_one) {
    out.push_back(v.get<std::string>());
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) throw InputError(io::field::at(field, i), "must be a string");
      out.push_back(v[i].get<std::string>());
    }
  } else {
    throw InputError(field, allow_one ? "must be a string or an array of strings" : "must be an array of strings");
  }
  if (out.empty()) throw InputError(field, "names nothing");
  if (out.size() > kMaxSweepAxis) throw InputError(field, "lists more than " + number_text(kMaxSweepAxis) + " items");
  std::set<std::string> seen;
  for (const std::string& s : out)
    if (!seen.insert(s).second) throw InputError(field, "\"" + s + "\" is listed twice");
  return out;
}

// "L3", "L1+L4", "L3@5" -> the fault.
bool parse_fault_name(const std::string& text, SweepFault& f) {
  std::string legs = text, step;
  const auto at = text.find('@');
  if (at != std::string::npos) {
    legs = text.substr(0, at);
    step = text.substr(at + 1);
    if (step.empty() || step.size() > 5 || step.find_first_not_of("0123456789") != std::string::npos) return false;
    f.step = std::stoi(step);
    if (f.step > 10000) return false;
  }
  f.legs = 0;
  std::size_t i = 0;
  while (i < legs.size()) {
    if (legs[i] != 'L' || i + 1 >= legs.size() || legs[i + 1] < '1' || legs[i + 1] > '6') return false;
    const LegMask bit = leg_bit(legs[i + 1] - '1');
    if (f.legs & bit) return false;
    f.legs = static_cast<LegMask>(f.legs | bit);
    i += 2;
    if (i < legs.size()) {
      if (legs[i] != '+') return false;
      ++i;
      if (i == legs.size()) return false;
    }
  }
  return f.legs != 0;
}

const json& member(const json& spec, const char* key) { return spec.at(key); }

void check_keys(const json& obj, const std::set<std::string>& known, const std::string& field) {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!known.count(it.key()))
      throw InputError(io::field::at(field, it.key()), "is not a field of " + (field.empty() ? std::string("a sweep spec") : field) +
                                                           " (known: " + join({known.begin(), known.end()}) + ")");
}

std::uint64_t whole(const json& v, const std::string& field, std::uint64_t lo, std::uint64_t hi) {
  if (!v.is_number_integer() && !v.is_number_unsigned())
    throw InputError(field, "must be a whole number");
  if (v.is_number_integer() && v.get<long long>() < 0) throw InputError(field, "must be at least " + number_text(lo));
  const std::uint64_t x = v.get<std::uint64_t>();
  if (x < lo || x > hi) throw InputError(field, "must be in [" + number_text(lo) + ", " + number_text(hi) + "]");
  return x;
}

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string fnv1a64_hex(const std::string& text) {  // FNV-1a 64, then mixed
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  // splitmix64's finaliser: keys that differ in one character get ids that look unrelated.
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::uint64_t> parse_seed_list(const json& value, const std::string& field) {
  if (value.is_string()) return parse_range_text(value.get<std::string>(), field);
  if (value.is_number()) return {whole(value, field, 0, static_cast<std::uint64_t>(INT64_MAX))};
  if (!value.is_array()) throw InputError(field, "must be a number, a range text such as \"1-10\", or an array of numbers");
  std::set<std::uint64_t> out;
  for (std::size_t i = 0; i < value.size(); ++i)
    if (!out.insert(whole(value[i], io::field::at(field, i), 0, static_cast<std::uint64_t>(INT64_MAX))).second)
      throw InputError(io::field::at(field, i), "is listed twice");
  if (out.empty()) throw InputError(field, "names no seed");
  if (out.size() > kMaxSweepAxis) throw InputError(field, "lists more than " + number_text(kMaxSweepAxis) + " seeds");
  return {out.begin(), out.end()};
}

std::string SweepFault::name() const {
  if (legs == 0) return "none";
  std::string s;
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(legs, i)) s += (s.empty() ? "L" : "+L") + std::to_string(i + 1);
  return s + (step > 0 ? "@" + std::to_string(step) : std::string());
}

MapSpec SweepMap::load() const {
  switch (kind) {
    case Kind::Named:
    case Kind::File: return io::load_map(source);
    case Kind::Family: return make_family_map(source, seed);
    case Kind::Random: {
      MapSpec m;
      m.name = key;
      m.random = RandomField{density, seed};
      return m;
    }
  }
  throw std::logic_error("SweepMap::load: unknown kind");
}

std::string SweepRun::params_text() const { return join(sets, " "); }

std::string SweepRun::key() const {
  return "map=" + map->key + "|preset=" + preset + "|params=" + params_text() + "|faults=" + fault.name() +
         "|method=" + method + "|seed=" + std::to_string(seed);
}

std::string SweepRun::id() const { return fnv1a64_hex(key()); }

std::string SweepRun::plan_file(bool with_preset, bool with_params) const {
  std::string name = map->key + "-" + method + "-" + fault.name() + "-s" + std::to_string(seed);
  if (with_preset) name += "-" + preset;
  if (with_params)
    for (const std::string& set : sets) name += "-" + set;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.' && c != '@' && c != '+' && c != '=') c = '_';
  return "plans/" + name + ".json";
}

std::uint64_t SweepSpec::run_count() const {
  return static_cast<std::uint64_t>(maps.size()) * presets.size() * combos.size() * faults.size() * methods.size() *
         (seeds_from_map ? 1 : seeds.size());
}

SweepRun SweepSpec::run(std::uint64_t index) const {
  if (index >= run_count()) throw std::out_of_range("SweepSpec::run: index past the last run");
  SweepRun r;
  r.index = index;
  std::uint64_t rest = index;
  const auto digit = [&rest](std::size_t n) {
    const std::uint64_t d = rest % n;
    rest /= n;
    return static_cast<std::size_t>(d);
  };
  const std::size_t seed_i = seeds_from_map ? 0 : digit(seeds.size());
  r.method = methods[digit(methods.size())];
  r.fault = faults[digit(faults.size())];
  r.sets = combos[digit(combos.size())];
  r.preset = presets[digit(presets.size())];
  r.map = &maps[digit(maps.size())];
  r.seed = seeds_from_map ? r.map->seed : seeds[seed_i];
  return r;
}

PlanRequest SweepSpec::request(const SweepRun& run, const MapSpec& map, const RobotGeometry& geometry) const {
  PlanRequest rq;
  rq.map = map;
  rq.robot = geometry;
  rq.params = io::preset_from_text(run.preset);
  apply_sets(rq.params, run.sets);
  if (rq.params.time_limit_s == 0 || rq.params.time_limit_s > run_time_limit_s) rq.params.time_limit_s = run_time_limit_s;
  rq.method = *method_from_name(run.method);
  rq.seed = run.seed;
  rq.faults = FaultSchedule::from_mask(run.fault.legs, run.fault.step);
  return rq;
}

SweepSpec parse_sweep_spec(const json& spec, const std::filesystem::path& base_dir) {
  if (!spec.is_object()) throw InputError("", "a sweep spec must be a JSON object");
  check_keys(spec, {"name", "maps", "methods", "seeds", "faults", "fault_steps", "presets", "params", "robot",
                    "run_time_limit_s", "report", "description", "save_plans"},
             "");
  SweepSpec s;
  s.source = spec;
  s.base_dir = base_dir;
  s.hash = fnv1a64_hex(spec.dump());

  if (!spec.contains("name") || !spec["name"].is_string()) throw InputError("name", "is required: a string");
  s.name = spec["name"].get<std::string>();
  if (s.name.empty() || s.name.size() > 64 || s.name.find_first_not_of(
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") != std::string::npos || s.name[0] == '.')
    throw InputError("name", "must be 1-64 characters of A-Z a-z 0-9 . _ - (not starting with '.')");
  if (spec.contains("description") && !spec["description"].is_string()) throw InputError("description", "must be a string");

  // Maps.
  if (!spec.contains("maps")) throw InputError("maps", "is required: an array of map names, files, families or random fields");
  const json& maps = member(spec, "maps");
  if (!maps.is_array() || maps.empty()) throw InputError("maps", "must be a non-empty array");
  std::set<std::string> keys;
  const auto add_map = [&](SweepMap m, const std::string& field) {
    if (!keys.insert(m.key).second) throw InputError(field, "gives map \"" + m.key + "\" a second time");
    if (s.maps.size() >= kMaxSweepMaps) throw InputError("maps", "expands to more than " + number_text(kMaxSweepMaps) + " maps");
    s.maps.push_back(std::move(m));
  };
  const std::vector<std::string> families = family_names();
  const std::vector<std::string> builtin = io::builtin_map_names();
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const std::string field = io::field::at("maps", i);
    const json& m = maps[i];
    if (m.is_string()) {
      const std::string text = m.get<std::string>();
      SweepMap sm;
      if (text.find('/') != std::string::npos || (text.size() > 5 && text.substr(text.size() - 5) == ".json")) {
        sm.kind = SweepMap::Kind::File;
        std::filesystem::path p(text);
        if (p.is_relative()) p = base_dir / p;
        sm.source = p.lexically_normal().string();
        MapSpec loaded;
        try {
          loaded = io::load_map(sm.source);
        } catch (const InputError& e) {  // apply_sets names its option ("--set"): name the spec field instead
          throw InputError(field, e.field().empty() ? e.message() : e.message().substr(e.field().size() + 2));
        }
        sm.key = loaded.name.empty() ? p.stem().string() : loaded.name;
      } else {
        if (std::find(builtin.begin(), builtin.end(), text) == builtin.end())
          throw InputError(field, "\"" + text + "\" is neither a built-in map (" + join(builtin) +
                                      ") nor a map file (a path with '/' or ending in .json)");
        sm.kind = SweepMap::Kind::Named;
        sm.source = sm.key = text;
      }
      add_map(sm, field);
    } else if (m.is_object() && m.contains("family")) {
      check_keys(m, {"family", "seeds"}, field);
      if (!m["family"].is_string()) throw InputError(io::field::at(field, "family"), "must be a string");
      const std::string family = m["family"].get<std::string>();
      if (std::find(families.begin(), families.end(), family) == families.end())
        throw InputError(io::field::at(field, "family"), "unknown terrain family \"" + family + "\" (known: " + join(families) + ")");
      if (!m.contains("seeds")) throw InputError(io::field::at(field, "seeds"), "is required: the terrain seeds, e.g. \"1-100\"");
      for (std::uint64_t seed : parse_seed_list(m["seeds"], io::field::at(field, "seeds"))) {
        SweepMap sm;
        sm.kind = SweepMap::Kind::Family;
        sm.source = family;
        sm.seed = seed;
        sm.key = "family-" + family + "-seed" + std::to_string(seed);  // as generate_family names it
        add_map(sm, field);
      }
    } else if (m.is_object() && m.contains("random")) {
      check_keys(m, {"random", "maps", "seed"}, field);
      const int density = static_cast<int>(whole(m["random"], io::field::at(field, "random"), 0, 999));
      const int count = m.contains("maps") ? static_cast<int>(whole(m["maps"], io::field::at(field, "maps"), 1, 999)) : 1;
      const std::uint64_t seed = m.contains("seed") ? whole(m["seed"], io::field::at(field, "seed"), 0, 9000000000000ULL) : 1;
      for (int k = 0; k < count; ++k) {
        SweepMap sm;
        sm.kind = SweepMap::Kind::Random;
        sm.density = density;
        sm.map_index = k;
        sm.seed = bench_map_seed(seed, density, k);
        sm.key = "random-" + std::to_string(density) + "-" + std::to_string(k) + "-s" + std::to_string(sm.seed);
        add_map(sm, field);
      }
    } else {
      throw InputError(field, "must be a built-in map name, a map file path, {\"family\": NAME, \"seeds\": RANGE} or "
                              "{\"random\": DENSITY, \"maps\": N, \"seed\": S}");
    }
  }

  // Methods.
  if (!spec.contains("methods")) throw InputError("methods", "is required: method names (see `hexplan methods`)");
  s.methods = string_list(spec["methods"], "methods");
  for (std::size_t i = 0; i < s.methods.size(); ++i)
    if (!method_from_name(s.methods[i]))
      throw InputError(io::field::at("methods", i), "unknown method \"" + s.methods[i] + "\" (see `hexplan methods`)");

  // Planner seeds.
  if (spec.contains("seeds") && spec["seeds"].is_string() && spec["seeds"].get<std::string>() == "map") {
    s.seeds_from_map = true;
  } else {
    s.seeds = spec.contains("seeds") ? parse_seed_list(spec["seeds"], "seeds") : std::vector<std::uint64_t>{1};
  }

  // Fault cases: named sets expand at each fault step; "L3@5" gives its own step.
  std::vector<std::uint64_t>& steps = s.fault_steps;
  if (spec.contains("fault_steps")) {
    steps = parse_seed_list(spec["fault_steps"], "fault_steps");
    if (steps.back() > 10000) throw InputError("fault_steps", "steps must be at most 10000");
  }
  s.fault_items = spec.contains("faults") ? string_list(spec["faults"], "faults") : std::vector<std::string>{"none"};
  const std::vector<std::string>& fault_items = s.fault_items;
  const auto add_fault = [&](const SweepFault& f) {
    for (const SweepFault& g : s.faults)
      if (g.legs == f.legs && g.step == f.step) return;
    s.faults.push_back(f);
  };
  for (std::size_t i = 0; i < fault_items.size(); ++i) {
    const std::string& item = fault_items[i];
    std::vector<LegMask> sets;
    if (item == "none") {
      add_fault({0, 0});
      continue;
    } else if (item == "singles") {
      for (int l = 0; l < kLegs; ++l) sets.push_back(leg_bit(l));
    } else if (item == "opposite") {
      for (int l = 0; l < kLegs / 2; ++l) sets.push_back(static_cast<LegMask>(leg_bit(l) | leg_bit(l + kLegs / 2)));
    } else if (item == "pairs") {
      for (int a = 0; a < kLegs; ++a)
        for (int b = a + 1; b < kLegs; ++b) sets.push_back(static_cast<LegMask>(leg_bit(a) | leg_bit(b)));
    } else {
      SweepFault f;
      if (!parse_fault_name(item, f))
        throw InputError(io::field::at("faults", i), "\"" + item + "\" is not a fault set (none, singles, opposite, pairs, "
                                                       "or legs such as \"L3\", \"L1+L4\", \"L3@5\" for a fault at step 5)");
      if (item.find('@') != std::string::npos) {
        add_fault(f);
        continue;
      }
      sets.push_back(f.legs);
    }
    for (LegMask legs : sets)
      for (std::uint64_t k : steps) add_fault({legs, static_cast<int>(k)});
  }

  // Presets and the parameter grid (each value checked by the planner's own parameter rules).
  s.presets = spec.contains("presets") ? string_list(spec["presets"], "presets") : std::vector<std::string>{kDefaultPreset};
  for (std::size_t i = 0; i < s.presets.size(); ++i) io::preset_from_text(s.presets[i], io::field::at("presets", i));
  s.combos = {{}};
  if (spec.contains("params")) {
    const json& grid = spec["params"];
    if (!grid.is_object()) throw InputError("params", "must be an object of parameter names and arrays of values");
    for (auto it = grid.begin(); it != grid.end(); ++it) {
      const std::string field = io::field::at("params", it.key());
      std::vector<double> values;
      if (it.value().is_number()) {
        values.push_back(it.value().get<double>());
      } else if (it.value().is_array() && !it.value().empty()) {
        for (std::size_t i = 0; i < it.value().size(); ++i) {
          if (!it.value()[i].is_number()) throw InputError(io::field::at(field, i), "must be a number");
          values.push_back(it.value()[i].get<double>());
        }
      } else {
        throw InputError(field, "must be a number or a non-empty array of numbers");
      }
      std::vector<std::vector<std::string>> next;
      for (const auto& c : s.combos)
        for (double v : values) {
          if (!std::isfinite(v)) throw InputError(field, "must be finite");
          std::vector<std::string> d = c;
          d.push_back(it.key() + "=" + format_value(v));
          next.push_back(std::move(d));
        }
      if (next.size() > kMaxSweepAxis) throw InputError("params", "makes more than " + number_text(kMaxSweepAxis) + " combinations");
      s.combos = std::move(next);
      for (const std::string& preset : s.presets) {  // a name or a value the planner refuses: the field named
        Params p = io::preset_from_text(preset);
        for (double v : values) try {
          apply_sets(p, {it.key() + "=" + format_value(v)});
        } catch (const InputError& e) {  // apply_sets names its option ("--set"): name the spec field instead
          throw InputError(field, e.field().empty() ? e.message() : e.message().substr(e.field().size() + 2));
        }
      }
    }
  }

  if (spec.contains("robot")) {
    if (!spec["robot"].is_string()) throw InputError("robot", "must be a robot name or file");
    s.robot = spec["robot"].get<std::string>();
    if (s.robot.find('/') != std::string::npos && std::filesystem::path(s.robot).is_relative())
      s.robot = (base_dir / s.robot).lexically_normal().string();
    try {
      io::load_robot(s.robot);
    } catch (const InputError& e) {
      throw InputError("robot", e.message());
    }
  }
  if (spec.contains("run_time_limit_s")) {
    const json& v = spec["run_time_limit_s"];
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.001 || v.get<double>() > 86400)
      throw InputError("run_time_limit_s", "must be a number of seconds in [0.001, 86400]");
    s.run_time_limit_s = v.get<double>();
  }
  if (spec.contains("save_plans")) {
    if (!spec["save_plans"].is_boolean()) throw InputError("save_plans", "must be true or false");
    s.save_plans = spec["save_plans"].get<bool>();
  }
  if (spec.contains("report")) {
    const json& r = spec["report"];
    if (!r.is_string() || (r != "bench" && r != "faults" && r != "families" && r != "none"))
      throw InputError("report", "must be \"bench\", \"faults\", \"families\" (also write that command's files) or \"none\"");
    s.report = r == "none" ? "" : r.get<std::string>();
    const auto every_map = [&](SweepMap::Kind a, SweepMap::Kind b, const char* what) {
      for (const SweepMap& m : s.maps)
        if (m.kind != a && m.kind != b)
          throw InputError("report", "\"" + s.report + "\" needs " + what + " only; map \"" + m.key + "\" is not one");
    };
    if (s.report == "bench") every_map(SweepMap::Kind::Random, SweepMap::Kind::Random, "random fields ({\"random\": DENSITY, ...})");
    if (s.report == "faults") every_map(SweepMap::Kind::Named, SweepMap::Kind::File, "built-in maps or map files");
    if (s.report == "families") every_map(SweepMap::Kind::Family, SweepMap::Kind::Family, "terrain families");
    if (s.report == "faults" || s.report == "families") {
      if (s.presets.size() != 1 || s.combos.size() != 1)
        throw InputError("report", "\"" + s.report + "\" tabulates one preset and one parameter set: the spec has " +
                                       std::to_string(s.presets.size()) + " presets and " + std::to_string(s.combos.size()) + " combinations");
      if (!s.save_plans) throw InputError("report", "\"" + s.report + "\" reads the plans back: it needs \"save_plans\": true");
      if (s.seeds_from_map) throw InputError("report", "\"" + s.report + "\" needs planner seeds, not \"seeds\": \"map\"");
    }
    if (s.report == "families" && (s.faults.empty() || s.faults[0].legs != 0))
      throw InputError("report", "\"families\" compares with the healthy robot: \"faults\" must list \"none\" first");
  }

  // The product, with overflow checked before it is formed.
  std::uint64_t total = 1;
  for (std::uint64_t n : {static_cast<std::uint64_t>(s.maps.size()), static_cast<std::uint64_t>(s.presets.size()),
                          static_cast<std::uint64_t>(s.combos.size()), static_cast<std::uint64_t>(s.faults.size()),
                          static_cast<std::uint64_t>(s.methods.size()),
                          static_cast<std::uint64_t>(s.seeds_from_map ? 1 : s.seeds.size())}) {
    if (n == 0 || total > kMaxSweepRuns / n)
      throw InputError("", "the spec makes more than " + number_text(kMaxSweepRuns) + " runs (maps x presets x params x faults x methods x seeds)");
    total *= n;
  }
  return s;
}

SweepSpec parse_command_spec(json spec, const std::vector<std::string>& sets,
                             const std::vector<std::pair<std::string, std::string>>& options) {
  json grid = json::object();
  for (const std::string& item : sets) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--set", "expects name=value, got \"" + item + "\"");
    const std::string text = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError("--set " + item.substr(0, eq), "must be a finite number, got \"" + text + "\"");
    grid[item.substr(0, eq)] = v;
  }
  if (!grid.empty()) spec["params"] = grid;
  try {
    return parse_sweep_spec(spec, ".");
  } catch (const InputError& e) {
    const std::string& f = e.field();
    std::string option = "--" + f;
    for (const auto& [field, name] : options)
      if (f.rfind(field, 0) == 0) {
        option = name;
        break;
      }
    throw InputError(option, f.empty() ? e.message() : e.message().substr(f.size() + 2));
  }
}

SweepSpec load_sweep_spec(const std::filesystem::path& file) {
  const json spec = io::parse_json(io::read_file(file), file.string());
  const std::filesystem::path base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  try {
    return parse_sweep_spec(spec, base);
  } catch (const InputError& e) {
    throw InputError(file.string(), e.message());
  }
}

}  // namespace hexplan::cli
