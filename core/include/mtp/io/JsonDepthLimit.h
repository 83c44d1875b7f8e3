#pragma once
// JSON from files and run-file columns is parsed with a nesting limit, before anything recurses
// over it (copying, comparing, dumping a document recurse once per level: 100 000 nested arrays
// overflow the stack). Legitimate profiles and run parameters nest a handful of levels.

#include <istream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace mtp {

/// Deepest nesting of arrays / objects accepted from outside.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `in` as JSON. Throws ConfigError("", …) naming `name`: "'NAME' is not valid JSON: …" or
/// "'NAME' nests JSON deeper than 64 levels (refused)".
nlohmann::json parseJsonDepthLimited(std::istream& in, const std::string& name);

/// Parses `text`; nullopt when it is not JSON or nests deeper than kMaxJsonDepth.
std::optional<nlohmann::json> parseJsonDepthLimited(const std::string& text);

}  // namespace mtp
