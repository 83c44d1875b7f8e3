#pragma once
// The one JSON text parser for input from outside (profiles, pose files, run-file columns): the
// nesting is limited before anything recurses over the document (copying, comparing, dumping a
// document recurse once per level: 100 000 nested arrays overflow the stack), and every error
// names the dotted key where the parser stood. Legitimate documents nest a handful of levels.

#include <istream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace mtp {

/// Deepest nesting of arrays / objects accepted from outside.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text` from `file`. Throws ConfigError(KEY, what, file) with KEY the dotted path of the
/// parser's position: "nested deeper than 64 levels", "number too large for a double (beyond
/// ±1.8e308)" (1e999) or "not valid JSON: …".
nlohmann::json parseJsonText(std::string_view text, const std::string& file);

/// parseJsonText of everything `in` holds, read from `name`.
nlohmann::json parseJsonDepthLimited(std::istream& in, const std::string& name);

/// Parses `text`; nullopt when it is not JSON or nests deeper than kMaxJsonDepth.
std::optional<nlohmann::json> parseJsonDepthLimited(const std::string& text);

}  // namespace mtp
