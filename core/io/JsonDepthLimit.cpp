// Depth-limited JSON parsing (nlohmann's parser callback reports the depth of every value).
#include "mtp/io/JsonDepthLimit.h"

#include "mtp/io/ConfigError.h"

namespace mtp {
namespace {

struct TooDeep {};

/// Callback that refuses to open a container below kMaxJsonDepth (throws TooDeep out of parse()).
nlohmann::json::parser_callback_t depthGuard() {
  return [](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      throw TooDeep{};
    return true;
  };
}

}  // namespace

nlohmann::json parseJsonDepthLimited(std::istream& in, const std::string& name) {
  try {
    return nlohmann::json::parse(in, depthGuard());
  } catch (const TooDeep&) {
    throw ConfigError("",
                      "'" + name + "' nests JSON deeper than " + std::to_string(kMaxJsonDepth) + " levels (refused)");
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError("", "'" + name + "' is not valid JSON: " + e.what());
  }
}

std::optional<nlohmann::json> parseJsonDepthLimited(const std::string& text) {
  try {
    return nlohmann::json::parse(text, depthGuard());
  } catch (const TooDeep&) {
    return std::nullopt;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace mtp
