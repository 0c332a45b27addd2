#include "test_plans.h"

#include "golden.h"
#include "io/files.h"

#include <map>
#include <mutex>

namespace hexplan::render::testing {

const StoredPlan& stored_plan(const std::string& name) {
  static std::mutex m;
  static std::map<std::string, StoredPlan> cache;
  std::lock_guard<std::mutex> lock(m);
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const auto path = golden_dir() / "plans" / (name + ".json");
  const io::json j = io::parse_json(io::read_file(path), path.string());
  StoredPlan sp;
  sp.plan = io::plan_from_json(j);
  if (j.contains("tree")) sp.tree = io::tree_from_json(j.at("tree"));
  return cache.emplace(name, std::move(sp)).first->second;
}

}  // namespace hexplan::render::testing
