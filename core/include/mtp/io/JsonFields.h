#pragma once
// Typed, validated reads from a JSON object; every failure is a ConfigError naming the dotted key.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mtp/io/ConfigError.h"

namespace mtp {

/// Reads the members of one JSON object found at dotted path `path`.
class JsonFields {
 public:
  /// `obj` must be an object; throws ConfigError(path) otherwise.
  JsonFields(const nlohmann::json& obj, std::string path);

  /// Child object `key` (required unless `optional`, then an empty object is used when absent).
  JsonFields object(const std::string& key, bool optional = false) const;
  bool has(const std::string& key) const;

  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;
  /// Number in [lo, hi].
  double inRange(const std::string& key, double lo, double hi) const;
  double inRange(const std::string& key, double lo, double hi, double fallback) const;
  /// Number in (0, hi].
  double positiveUpTo(const std::string& key, double hi) const;
  double positiveUpTo(const std::string& key, double hi, double fallback) const;
  /// Whole number (an integer, or a float with no fraction) in the int range.
  int integer(const std::string& key) const;
  /// Whole number in [lo, hi].
  int integerIn(const std::string& key, int lo, int hi) const;
  int integerIn(const std::string& key, int lo, int hi, int fallback) const;
  int positiveInt(const std::string& key) const;
  int positiveInt(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// One of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  const nlohmann::json& raw(const std::string& key) const;

  /// Dotted path of member `key`.
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const nlohmann::json& json() const { return obj_; }

 private:
  const nlohmann::json& required(const std::string& key) const;
  const nlohmann::json& obj_;
  std::string path_;
};

}  // namespace mtp
