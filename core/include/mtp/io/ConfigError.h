#pragma once
// Configuration-boundary error: names the offending key as a dotted path (e.g. `camera.pixel_um`)
// and, when it came from a file, the file.

#include <stdexcept>
#include <string>

namespace mtp {

/// A profile/setup/path file is missing a key, has a wrong type or an impossible value.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& what, std::string file = {})
      : std::runtime_error(format(file, key, what)), key_(std::move(key)), detail_(what), file_(std::move(file)) {}
  /// Dotted path of the offending key ("" when the whole document is at fault).
  const std::string& key() const { return key_; }
  /// What is wrong with it, without the key and the file.
  const std::string& detail() const { return detail_; }
  /// The file it was read from ("" when not known).
  const std::string& file() const { return file_; }
  /// The same error, read from `file`.
  ConfigError inFile(const std::string& file) const { return ConfigError(key_, detail_, file); }

 private:
  static std::string format(const std::string& file, const std::string& key, const std::string& what) {
    std::string s = file.empty() ? std::string() : "'" + file + "': ";
    return s + (key.empty() ? what : key + ": " + what);
  }
  std::string key_;
  std::string detail_;
  std::string file_;
};

}  // namespace mtp
