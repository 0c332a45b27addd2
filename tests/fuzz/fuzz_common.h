#pragma once
// Shared by the libFuzzer targets (tests/fuzz, README there): input bytes as text, and
// the rule every target checks: a codec either accepts its input or throws the error its
// contract names (io::InputError, http::ApiError); anything else (another exception, a
// crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

namespace hexplan::fuzz {
inline std::string text(const std::uint8_t* data, std::size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }
}  // namespace hexplan::fuzz
