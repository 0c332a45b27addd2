#include "io/tree_codec.h"


namespace hexplan::io {

using namespace field;

json tree_to_json(const std::vector<TreeNodeRecord>& tree) {
  // Columns rather than objects: a 100,000-node tree stays a few megabytes.
  json id = json::array(), parent = json::array(), depth = json::array(), visits = json::array(),
       value = json::array(), step = json::array(), advance = json::array(), support = json::array(),
       on_plan = json::array(), x = json::array(), y = json::array();
  for (const TreeNodeRecord& n : tree) {
    id.push_back(n.id);
    parent.push_back(n.parent == 0xFFFFFFFFu ? json(nullptr) : json(n.parent));
    depth.push_back(n.depth);
    visits.push_back(n.visits);
    value.push_back(n.value);
    step.push_back(n.step);
    advance.push_back(n.advance);
    x.push_back(n.x);
    y.push_back(n.y);
    support.push_back(support_state_string(n.support));
    on_plan.push_back(n.on_plan);
  }
  return {{"id", id}, {"parent", parent}, {"depth", depth}, {"visits", visits}, {"value", value},
          {"step", step}, {"advance", advance}, {"x", x}, {"y", y}, {"support", support}, {"on_plan", on_plan}};
}

std::vector<TreeNodeRecord> tree_from_json(const json& j, const std::string& field) {
  expect_object(j, field);
  const json& id = require(j, field, "id");
  if (!id.is_array()) throw InputError(at(field, "id"), "must be an array");
  const std::size_t n = id.size();
  auto column = [&](const char* key) -> const json& {
    const json& c = require(j, field, key);
    if (!c.is_array() || c.size() != n) throw InputError(at(field, key), "must be an array as long as id");
    return c;
  };
  const json &parent = column("parent"), &depth = column("depth"), &visits = column("visits"),
             &value = column("value"), &step = column("step"), &advance = column("advance"),
             &on_plan = column("on_plan"), &x = column("x"), &y = column("y"), &support = column("support");
  std::vector<TreeNodeRecord> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    TreeNodeRecord& r = out[i];
    r.id = static_cast<std::uint32_t>(integer(id[i], at(at(field, "id"), i), 0, UINT32_MAX - 1));
    r.parent = parent[i].is_null() ? 0xFFFFFFFFu
                                   : static_cast<std::uint32_t>(integer(parent[i], at(at(field, "parent"), i), 0, UINT32_MAX - 1));
    r.depth = static_cast<std::uint32_t>(integer(depth[i], at(at(field, "depth"), i), 0, UINT32_MAX - 1));
    r.visits = static_cast<std::uint32_t>(integer(visits[i], at(at(field, "visits"), i), 0, UINT32_MAX - 1));
    r.value = number(value[i], at(at(field, "value"), i), -1e9, 1e9);
    r.step = number(step[i], at(at(field, "step"), i));
    r.advance = number(advance[i], at(at(field, "advance"), i));
    r.on_plan = boolean(on_plan[i], at(at(field, "on_plan"), i));
    r.x = number(x[i], at(at(field, "x"), i));
    r.y = number(y[i], at(at(field, "y"), i));
    // "010101": s1..s6, 1 = support
    const std::string s = string(support[i], at(at(field, "support"), i), kLegs);
    if (s.size() != kLegs || s.find_first_not_of("01") != std::string::npos)
      throw InputError(at(at(field, "support"), i), "must be six of 0 and 1 (s1..s6), got \"" + s + "\"");
    for (int leg = 0; leg < kLegs; ++leg)
      if (s[static_cast<std::size_t>(leg)] == '1') r.support |= leg_bit(leg);
  }
  return out;
}

}  // namespace hexplan::io
