#include "io/params_codec.h"


namespace hexplan::io {

using namespace field;

Params preset_from_text(const std::string& name, const std::string& field) {
  for (const std::string& p : preset_names())
    if (name == p) return preset_params(p);
  throw InputError(field, "unknown preset \"" + name + "\" (known: paper, extended)");
}

Params params_from_json(const json& j, Params base, const std::string& field) {
  if (j.is_null()) return base;
  expect_object(j, field);
  if (auto it = j.find("preset"); it != j.end()) base = preset_from_text(string(*it, at(field, "preset"), 40), at(field, "preset"));
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "preset") continue;
    const std::string f = at(field, it.key());
    if (!find_param(it.key())) throw InputError(f, "is not a known parameter (see GET /api/params)");
    if (!it->is_number()) throw InputError(f, "must be a number");
    const std::string err = set_param(base, it.key(), it->get<double>());
    if (!err.empty()) throw InputError(f, err);
  }
  return base;
}

json params_to_json(const Params& p) {
  json j = json::object();
  j["preset"] = p.preset;
  for (const ParamInfo& info : param_registry()) {
    const double v = info.get(p);
    if (info.integer) j[info.name] = static_cast<std::int64_t>(v);
    else j[info.name] = v;
  }
  return j;
}

json param_registry_json() {
  json arr = json::array();
  for (const ParamInfo& p : param_registry())
    arr.push_back({{"name", p.name},
                   {"default", p.default_value},
                   {"paper", p.paper_value},
                   {"min", p.min_value},
                   {"max", p.max_value},
                   {"integer", p.integer},
                   {"unit", p.unit},
                   {"methods", p.methods},
                   {"help", p.help}});
  return arr;
}

json method_registry_json() {
  json arr = json::array();
  for (const MethodInfo& m : method_registry())
    arr.push_back({{"name", m.name}, {"title", m.title}, {"search", m.search}, {"help", m.help}});
  return arr;
}

}  // namespace hexplan::io
