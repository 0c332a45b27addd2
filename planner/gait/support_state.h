#pragma once
// Support states (docs/model.md §4, paper Table I): 6 bits, one per leg, 1 = support during the
// coming transition, 0 = swing. Bit i of a LegMask is leg L(i+1).
#include <array>
#include <cstdint>
#include <string>

namespace hexplan {

using LegMask = std::uint8_t;
constexpr LegMask kAllLegs = 0x3F;
constexpr int kSupportStateCount = 42;

constexpr bool has_leg(LegMask m, int leg) { return (m >> leg) & 1u; }
constexpr LegMask leg_bit(int leg) { return static_cast<LegMask>(1u << leg); }
int leg_count(LegMask m);

// The two tripods: {L1, L3, L5} and {L2, L4, L6}.
constexpr LegMask kTripodA = leg_bit(0) | leg_bit(2) | leg_bit(4);
constexpr LegMask kTripodB = leg_bit(1) | leg_bit(3) | leg_bit(5);

// The 42 support states with at least three support legs, in Table I order (the vector
// [s1..s6] read as a binary number with s1 the most significant bit, ascending).
const std::array<LegMask, kSupportStateCount>& support_state_table();
// 1-based Table I number of a support state, 0 when it is not in the table.
int support_state_number(LegMask support);
// "s1s2s3s4s5s6", e.g. "010101" for support legs L2, L4, L6.
std::string support_state_string(LegMask support);
// Leg list for messages, e.g. "L1, L3".
std::string leg_list(LegMask legs);

}  // namespace hexplan
