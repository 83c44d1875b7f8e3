#include "mtp/io/JsonFields.h"

#include <cmath>
#include <sstream>

namespace mtp {
namespace {
const nlohmann::json& emptyObject() {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  return kEmpty;
}
std::string typeName(const nlohmann::json& j) { return j.type_name(); }
}  // namespace

JsonFields::JsonFields(const nlohmann::json& obj, std::string path) : obj_(obj), path_(std::move(path)) {
  if (!obj_.is_object()) throw ConfigError(path_, "expected an object, found " + typeName(obj_));
}

bool JsonFields::has(const std::string& key) const { return obj_.contains(key) && !obj_.at(key).is_null(); }

const nlohmann::json& JsonFields::required(const std::string& key) const {
  if (!has(key)) throw ConfigError(keyPath(key), "required key is missing");
  return obj_.at(key);
}

const nlohmann::json& JsonFields::raw(const std::string& key) const { return required(key); }

JsonFields JsonFields::object(const std::string& key, bool optional) const {
  if (optional && !has(key)) return JsonFields(emptyObject(), keyPath(key));
  return JsonFields(required(key), keyPath(key));
}

double JsonFields::number(const std::string& key) const {
  const auto& j = required(key);
  if (!j.is_number()) throw ConfigError(keyPath(key), "expected a number, found " + typeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw ConfigError(keyPath(key), "must be finite");
  return v;
}

double JsonFields::number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

double JsonFields::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0)) {
    std::ostringstream os;
    os << "must be greater than zero, found " << v;
    throw ConfigError(keyPath(key), os.str());
  }
  return v;
}

double JsonFields::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

double JsonFields::inRange(const std::string& key, double lo, double hi) const {
  const double v = number(key);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "must lie in [" << lo << ", " << hi << "], found " << v;
    throw ConfigError(keyPath(key), os.str());
  }
  return v;
}

double JsonFields::inRange(const std::string& key, double lo, double hi, double fallback) const {
  return has(key) ? inRange(key, lo, hi) : fallback;
}

double JsonFields::positiveUpTo(const std::string& key, double hi) const {
  const double v = number(key);
  if (!(v > 0 && v <= hi)) {
    std::ostringstream os;
    os << "must lie in (0, " << hi << "], found " << v;
    throw ConfigError(keyPath(key), os.str());
  }
  return v;
}

double JsonFields::positiveUpTo(const std::string& key, double hi, double fallback) const {
  return has(key) ? positiveUpTo(key, hi) : fallback;
}

int JsonFields::integer(const std::string& key) const {
  const auto& j = required(key);
  if (!j.is_number_integer() && !(j.is_number_float() && std::floor(j.get<double>()) == j.get<double>()))
    throw ConfigError(keyPath(key),
                      "expected an integer, found " + typeName(j) + (j.is_number() ? " " + j.dump() : ""));
  // Unsigned values above 2^63 must not wrap: compare them as doubles.
  const double v = j.get<double>();
  if (v < -2147483648.0 || v > 2147483647.0) throw ConfigError(keyPath(key), "integer " + j.dump() + " out of range");
  return static_cast<int>(v);
}

int JsonFields::integerIn(const std::string& key, int lo, int hi) const {
  const auto& j = required(key);
  if (j.is_number() && !(j.get<double>() >= lo && j.get<double>() <= hi))
    throw ConfigError(keyPath(key), "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                        "], found " + j.dump());
  return integer(key);
}

int JsonFields::integerIn(const std::string& key, int lo, int hi, int fallback) const {
  return has(key) ? integerIn(key, lo, hi) : fallback;
}

int JsonFields::positiveInt(const std::string& key) const {
  const int v = integer(key);
  if (v <= 0) throw ConfigError(keyPath(key), "must be greater than zero, found " + std::to_string(v));
  return v;
}

int JsonFields::positiveInt(const std::string& key, int fallback) const {
  return has(key) ? positiveInt(key) : fallback;
}

bool JsonFields::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const auto& j = obj_.at(key);
  if (!j.is_boolean()) throw ConfigError(keyPath(key), "expected true or false, found " + typeName(j));
  return j.get<bool>();
}

std::string JsonFields::string(const std::string& key) const {
  const auto& j = required(key);
  if (!j.is_string()) throw ConfigError(keyPath(key), "expected a string, found " + typeName(j));
  return j.get<std::string>();
}

std::string JsonFields::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string JsonFields::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string v = string(key);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  throw ConfigError(keyPath(key), "must be one of " + list + ", found \"" + v + "\"");
}

std::string JsonFields::choice(const std::string& key, const std::vector<std::string>& allowed,
                               const std::string& fallback) const {
  return has(key) ? choice(key, allowed) : fallback;
}

}  // namespace mtp
