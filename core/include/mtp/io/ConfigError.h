#pragma once
// Configuration-boundary error: names the offending key as a dotted path (e.g. `camera.pixel_um`).

#include <stdexcept>
#include <string>

namespace mtp {

/// A profile/setup/path file is missing a key, has a wrong type or an impossible value.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& what)
      : std::runtime_error(key.empty() ? what : key + ": " + what), key_(std::move(key)) {}
  /// Dotted path of the offending key ("" when the whole document is at fault).
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace mtp
