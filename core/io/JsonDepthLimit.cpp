// Depth-limited JSON parsing with the parser's position named in every error (nlohmann's parser
// callback reports every container start and end, key and value).
#include "mtp/io/JsonDepthLimit.h"

#include <iterator>
#include <vector>

#include "mtp/io/ConfigError.h"

namespace mtp {
namespace {

/// Dotted path of the parser's position, kept up to date by the parse callback.
class PathTracker {
 public:
  void push(bool array) { frames_.push_back({array, {}, 0}); }
  void pop() {
    if (!frames_.empty()) frames_.pop_back();
    nextElement();
  }
  void key(const std::string& k) {
    if (!frames_.empty()) frames_.back().key = k;
  }
  void nextElement() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::size_t depth() const { return frames_.size(); }
  std::string path() const {
    std::string p;
    for (const auto& f : frames_) {
      if (f.array)
        p += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty())
        p += (p.empty() ? "" : ".") + f.key;
    }
    return p;
  }

 private:
  struct Frame {
    bool array;
    std::string key;
    std::size_t index;
  };
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parseJsonText(std::string_view text, const std::string& file) {
  using json = nlohmann::json;
  PathTracker at;
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (at.depth() >= static_cast<std::size_t>(kMaxJsonDepth))
          throw ConfigError(at.path(), "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels", file);
        at.push(event == json::parse_event_t::array_start);
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        at.pop();
        break;
      case json::parse_event_t::key:
        at.key(parsed.is_string() ? parsed.get<std::string>() : std::string());
        break;
      case json::parse_event_t::value:
        at.nextElement();
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), track);
  } catch (const json::out_of_range&) {
    throw ConfigError(at.path(), "number too large for a double (beyond ±1.8e308)", file);
  } catch (const json::exception& e) {
    throw ConfigError(at.path(), std::string("not valid JSON: ") + e.what(), file);
  }
}

nlohmann::json parseJsonDepthLimited(std::istream& in, const std::string& name) {
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw ConfigError("", "read error", name);
  return parseJsonText(text, name);
}

std::optional<nlohmann::json> parseJsonDepthLimited(const std::string& text) {
  try {
    return parseJsonText(text, "");
  } catch (const ConfigError&) {
    return std::nullopt;
  }
}

}  // namespace mtp
