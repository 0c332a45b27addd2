#pragma once
// Small text helpers shared by the reports of bench, faults and sweep.
#include <cstdio>
#include <string>

namespace hexplan::cli {

// A CSV field (RFC 4180): in quotes, with quotes doubled, when it holds a comma, a quote or
// a newline; `always` quotes every field (faults.csv's text columns always were).
inline std::string csv_field(const std::string& s, bool always = false) {
  if (!always && s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// "42%" (rounded), or "-" for a part of nothing.
inline std::string percent(int part, int whole) {
  if (whole == 0) return "-";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * part / whole);
  return buf;
}

}  // namespace hexplan::cli
