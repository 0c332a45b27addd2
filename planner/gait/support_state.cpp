#include "gait/support_state.h"

namespace hexplan {

int leg_count(LegMask m) { return __builtin_popcount(m); }

const std::array<LegMask, kSupportStateCount>& support_state_table() {
  static const std::array<LegMask, kSupportStateCount> table = [] {
    std::array<LegMask, kSupportStateCount> t{};
    int k = 0;
    for (unsigned v = 0; v < 64; ++v) {  // v: s1 is bit 5 ... s6 is bit 0
      LegMask m = 0;
      for (int leg = 0; leg < 6; ++leg)
        if ((v >> (5 - leg)) & 1u) m |= leg_bit(leg);
      if (leg_count(m) >= 3) t[k++] = m;
    }
    return t;
  }();
  return table;
}

int support_state_number(LegMask support) {
  const auto& t = support_state_table();
  for (int i = 0; i < kSupportStateCount; ++i)
    if (t[i] == support) return i + 1;
  return 0;
}

std::string support_state_string(LegMask support) {
  std::string s(6, '0');
  for (int leg = 0; leg < 6; ++leg)
    if (has_leg(support, leg)) s[leg] = '1';
  return s;
}

std::string leg_list(LegMask legs) {
  std::string s;
  for (int leg = 0; leg < 6; ++leg)
    if (has_leg(legs, leg)) s += (s.empty() ? "L" : ", L") + std::to_string(leg + 1);
  return s;
}

}  // namespace hexplan
