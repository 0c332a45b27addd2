#include "io/fault_codec.h"

#include <sstream>

namespace hexplan::io {

using namespace field;

LegMask broken_from_json(const json& j, const std::string& field) {
  if (j.is_null()) return 0;
  if (!j.is_array()) throw InputError(field, "must be an array of leg numbers 1-6");
  if (j.size() > kLegs) throw InputError(field, "lists more than six legs");
  LegMask m = 0;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto leg = integer(j[i], at(field, i), 1, 6);
    if (has_leg(m, static_cast<int>(leg - 1))) throw InputError(at(field, i), "leg " + std::to_string(leg) + " is listed twice");
    m |= leg_bit(static_cast<int>(leg - 1));
  }
  return m;
}

LegMask broken_from_text(const std::string& text, const std::string& field) {
  LegMask m = 0;
  if (text.empty()) return 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.size() != 1 || item[0] < '1' || item[0] > '6')
      throw InputError(field, "leg numbers are 1-6 separated by commas, got \"" + item + "\"");
    const int leg = item[0] - '1';
    if (has_leg(m, leg)) throw InputError(field, "leg " + item + " is listed twice");
    m |= leg_bit(leg);
  }
  return m;
}

namespace {
void add_fault(FaultSchedule& f, std::int64_t leg, std::int64_t step, const std::string& field) {
  if (f.step[static_cast<std::size_t>(leg - 1)] != FaultSchedule::kNever)
    throw InputError(field, "leg " + std::to_string(leg) + " is listed twice");
  f.step[static_cast<std::size_t>(leg - 1)] = static_cast<int>(step);
}
}  // namespace

FaultSchedule faults_from_json(const json& j, const std::string& field, FaultSchedule base) {
  if (j.is_null()) return base;
  if (!j.is_array()) throw InputError(field, "must be an array of {\"leg\": 1-6, \"step\": k}");
  if (j.size() > kLegs) throw InputError(field, "lists more than six faults");
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string f = at(field, i);
    expect_object(j[i], f);
    for (auto it = j[i].begin(); it != j[i].end(); ++it)
      if (it.key() != "leg" && it.key() != "step") throw InputError(at(f, it.key()), "is not a field of a fault (leg, step)");
    const auto leg = integer(require(j[i], f, "leg"), at(f, "leg"), 1, 6);
    const auto step = j[i].contains("step") ? integer(j[i]["step"], at(f, "step"), 0, 10000) : 0;
    add_fault(base, leg, step, f);
  }
  return base;
}

FaultSchedule faults_from_text(const std::vector<std::string>& items, const std::string& field, FaultSchedule base) {
  for (const std::string& item : items) {
    const auto atpos = item.find('@');
    const std::string leg_text = item.substr(0, atpos);
    if (leg_text.size() != 1 || leg_text[0] < '1' || leg_text[0] > '6')
      throw InputError(field, "expects LEG or LEG@STEP with a leg 1-6, got \"" + item + "\"");
    long step = 0;
    if (atpos != std::string::npos) {
      const std::string st = item.substr(atpos + 1);
      char* end = nullptr;
      step = st.empty() ? -1 : std::strtol(st.c_str(), &end, 10);
      if (st.empty() || *end != '\0' || step < 0 || step > 10000)
        throw InputError(field, "expects LEG@STEP with a step 0-10000, got \"" + item + "\"");
    }
    add_fault(base, leg_text[0] - '0', step, field);
  }
  return base;
}

json faults_to_json(const FaultSchedule& faults) {
  json arr = json::array();
  for (int i = 0; i < kLegs; ++i)
    if (faults.step[i] != FaultSchedule::kNever) arr.push_back({{"leg", i + 1}, {"step", faults.step[i]}});
  return arr;
}

json broken_to_json(LegMask broken) {
  json arr = json::array();
  for (int i = 0; i < kLegs; ++i)
    if (has_leg(broken, i)) arr.push_back(i + 1);
  return arr;
}

}  // namespace hexplan::io
