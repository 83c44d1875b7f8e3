#include "mtp/io/ProfileCalibration.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <set>

#include "mtp/io/ConfigError.h"
#include "mtp/io/IoErrc.h"
#include "mtp/io/JsonFields.h"

namespace mtp {
namespace {

const char* const kStatuses[] = {"active", "superseded", "withdrawn"};

// Splits "a.b.c" into {"a", "b", "c"}; empty parts make the key invalid (returns {}).
std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      if (cur.empty()) return {};
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (cur.empty()) return {};
  parts.push_back(cur);
  return parts;
}

// Sets dotted key in doc (creating intermediate objects); null erases it. False when a parent
// on the way is not an object.
bool setValue(nlohmann::json& doc, const std::string& key, const nlohmann::json& value) {
  const auto parts = splitKey(key);
  if (parts.empty()) return false;
  nlohmann::json* node = &doc;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!node->is_object()) return false;
    if (!node->contains(parts[i]) || (*node)[parts[i]].is_null()) {
      if (value.is_null()) return true;  // erasing something absent
      (*node)[parts[i]] = nlohmann::json::object();
    }
    node = &(*node)[parts[i]];
  }
  if (!node->is_object()) return false;
  if (value.is_null())
    node->erase(parts.back());
  else
    (*node)[parts.back()] = value;
  return true;
}

const nlohmann::json& section(const nlohmann::json& doc) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  if (!doc.is_object() || !doc.contains("calibrations") || doc.at("calibrations").is_null()) return kEmpty;
  const auto& c = doc.at("calibrations");
  if (!c.is_object()) throw ConfigError("calibrations", std::string("expected an object, found ") + c.type_name());
  return c;
}

std::string joinedIds(const std::vector<std::string>& ids) {
  if (ids.empty()) return "uncalibrated";
  std::string s;
  for (const auto& id : ids) s += (s.empty() ? "" : " · ") + id;
  return s;
}

void ensureSection(nlohmann::json& doc) {
  if (!doc.contains("calibrations") || !doc["calibrations"].is_object()) doc["calibrations"] = nlohmann::json::object();
  auto& c = doc["calibrations"];
  if (!c.contains("active") || !c["active"].is_object()) c["active"] = nlohmann::json::object();
  if (!c.contains("history") || !c["history"].is_array()) c["history"] = nlohmann::json::array();
}

}  // namespace

nlohmann::json toJson(const CalibrationRecord& r) {
  return {{"id", r.id},
          {"kind", r.kind},
          {"date_utc", r.dateUtc},
          {"values", r.values},
          {"previous", r.previous},
          {"figures", r.figures},
          {"replaces", r.replaces},
          {"source", r.source},
          {"simulated", r.simulated},
          {"status", r.status}};
}

CalibrationRecord calibrationRecordFromJson(const nlohmann::json& j, const std::string& path) {
  const JsonFields f(j, path);
  CalibrationRecord r;
  r.id = f.string("id");
  if (r.id.empty()) throw ConfigError(f.keyPath("id"), "must not be empty");
  r.kind = f.string("kind");
  if (r.kind.empty()) throw ConfigError(f.keyPath("kind"), "must not be empty");
  r.dateUtc = f.string("date_utc", "");
  const auto objectOr = [&](const char* key) {
    if (!f.has(key)) return nlohmann::json::object();
    const auto& v = f.raw(key);
    if (!v.is_object()) throw ConfigError(f.keyPath(key), std::string("expected an object, found ") + v.type_name());
    return v;
  };
  r.values = objectOr("values");
  r.previous = objectOr("previous");
  r.figures = objectOr("figures");
  r.replaces = f.string("replaces", "");
  r.source = f.string("source", "");
  r.simulated = f.boolean("simulated", false);
  r.status = f.choice("status", {kStatuses[0], kStatuses[1], kStatuses[2]}, "active");
  return r;
}

std::vector<CalibrationRecord> calibrationHistory(const nlohmann::json& doc) {
  const auto& c = section(doc);
  std::vector<CalibrationRecord> out;
  if (!c.contains("history") || c.at("history").is_null()) return out;
  const auto& h = c.at("history");
  if (!h.is_array())
    throw ConfigError("calibrations.history", std::string("expected an array, found ") + h.type_name());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const std::string path = "calibrations.history[" + std::to_string(i) + "]";
    out.push_back(calibrationRecordFromJson(h[i], path));
    if (!ids.insert(out.back().id).second)
      throw ConfigError(path + ".id", "duplicate calibration id '" + out.back().id + "'");
  }
  return out;
}

std::map<std::string, std::string> activeCalibrations(const nlohmann::json& doc) {
  const auto& c = section(doc);
  std::map<std::string, std::string> out;
  if (!c.contains("active") || c.at("active").is_null()) return out;
  const auto& a = c.at("active");
  if (!a.is_object())
    throw ConfigError("calibrations.active", std::string("expected an object, found ") + a.type_name());
  for (const auto& [kind, id] : a.items()) {
    if (!id.is_string())
      throw ConfigError("calibrations.active." + kind, std::string("expected an id string, found ") + id.type_name());
    out[kind] = id.get<std::string>();
  }
  return out;
}

std::vector<std::string> activeCalibrationIds(const nlohmann::json& doc) {
  std::vector<std::string> ids;
  for (const auto& [kind, id] : activeCalibrations(doc)) ids.push_back(id);
  return ids;
}

Result<CalibrationRecord> activeCalibration(const nlohmann::json& doc, const std::string& kind) {
  const auto active = activeCalibrations(doc);
  const auto it = active.find(kind);
  if (it == active.end())
    return Result<CalibrationRecord>::fail(IoErrc::NoActiveCalibration,
                                           "the profile has no active " + kind + " calibration");
  for (const auto& r : calibrationHistory(doc))
    if (r.id == it->second) return r;
  return Result<CalibrationRecord>::fail(
      IoErrc::UnknownCalibrationId,
      "calibrations.active." + kind + " names '" + it->second + "', which is not in the history");
}

std::string calibrationStatusText(const nlohmann::json& doc) {
  std::vector<std::string> ids;
  try {
    ids = activeCalibrationIds(doc);
  } catch (const ConfigError& e) {
    return std::string("calibrations unreadable: ") + e.what();
  }
  return joinedIds(ids);
}

ProfileCalibrations profileCalibrations(const nlohmann::json& doc) {
  ProfileCalibrations c;
  c.history = calibrationHistory(doc);
  c.active = activeCalibrations(doc);
  for (const auto& [kind, activeId] : c.active) {
    const std::string& id = activeId;  // clang 14 cannot capture a structured binding
    const auto it = std::find_if(c.history.begin(), c.history.end(), [&](const auto& r) { return r.id == id; });
    if (it == c.history.end())
      throw ConfigError("calibrations.active." + kind, "names '" + id + "', which is not in calibrations.history");
    if (it->kind != kind)
      throw ConfigError("calibrations.active." + kind, "names '" + id + "', a record of kind '" + it->kind + "'");
  }
  return c;
}

std::vector<std::string> activeCalibrationIds(const ProfileCalibrations& calibrations) {
  std::vector<std::string> ids;
  for (const auto& [kind, id] : calibrations.active) ids.push_back(id);
  return ids;
}

std::string calibrationStatusText(const ProfileCalibrations& calibrations) {
  return joinedIds(activeCalibrationIds(calibrations));
}

std::string utcNowIso() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string newCalibrationId(const std::string& kind, const std::string& dateUtc, unsigned salt) {
  std::string compact;
  for (char c : dateUtc)
    if (c != '-' && c != ':') compact += c;
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04x", salt & 0xffffu);
  return kind + "-" + compact + "-" + hex;
}

Result<CalibrationRecord> applyCalibration(nlohmann::json& doc, CalibrationRecord rec) {
  using R = Result<CalibrationRecord>;
  if (!doc.is_object()) return R::fail(IoErrc::BadRecord, "the profile document is not an object");
  if (rec.kind.empty()) return R::fail(IoErrc::BadRecord, "calibration record without a kind");
  if (!rec.values.is_object() || rec.values.empty())
    return R::fail(IoErrc::BadRecord, "calibration record '" + rec.kind + "' sets no profile values");
  for (const auto& [key, v] : rec.values.items()) {
    if (splitKey(key).empty()) return R::fail(IoErrc::BadRecord, "'" + key + "' is not a dotted profile key");
    if (v.is_null()) return R::fail(IoErrc::BadRecord, "value of '" + key + "' is null");
  }
  auto history = calibrationHistory(doc);  // validates the section (throws ConfigError)
  auto active = activeCalibrations(doc);
  if (rec.dateUtc.empty()) rec.dateUtc = utcNowIso();
  if (rec.id.empty()) {
    unsigned salt = static_cast<unsigned>(std::hash<std::string>{}(rec.kind + rec.dateUtc + rec.values.dump()));
    for (int tries = 0; tries < 1000; ++tries, ++salt) {
      rec.id = newCalibrationId(rec.kind, rec.dateUtc, salt);
      if (std::none_of(history.begin(), history.end(), [&](const auto& h) { return h.id == rec.id; })) break;
    }
  }
  for (const auto& h : history)
    if (h.id == rec.id)
      return R::fail(IoErrc::DuplicateId, "calibration id '" + rec.id + "' is already in the profile");

  // Check every key can be written before changing anything.
  nlohmann::json trial = doc;
  rec.previous = nlohmann::json::object();
  for (const auto& [key, v] : rec.values.items()) {
    rec.previous[key] = profileValue(doc, key);
    if (!setValue(trial, key, v))
      return R::fail(IoErrc::BadRecord, "cannot write '" + key + "': a parent is not an object");
  }
  const auto it = active.find(rec.kind);
  rec.replaces = it == active.end() ? "" : it->second;
  rec.status = "active";

  doc = std::move(trial);
  ensureSection(doc);
  auto& jh = doc["calibrations"]["history"];
  for (auto& h : jh)
    if (h.value("id", "") == rec.replaces && !rec.replaces.empty()) h["status"] = "superseded";
  jh.push_back(toJson(rec));
  doc["calibrations"]["active"][rec.kind] = rec.id;
  return rec;
}

Result<CalibrationRecord> restorePreviousCalibration(nlohmann::json& doc, const std::string& kind) {
  using R = Result<CalibrationRecord>;
  auto current = activeCalibration(doc, kind);
  if (!current) return current;
  CalibrationRecord rec = *current;
  nlohmann::json trial = doc;
  for (const auto& [key, v] : rec.previous.items())
    if (!setValue(trial, key, v))
      return R::fail(IoErrc::BadRecord, "cannot restore '" + key + "': a parent is not an object");
  ensureSection(trial);
  auto& jh = trial["calibrations"]["history"];
  for (auto& h : jh) {
    if (h.value("id", "") == rec.id) h["status"] = "withdrawn";
    if (!rec.replaces.empty() && h.value("id", "") == rec.replaces) h["status"] = "active";
  }
  if (rec.replaces.empty())
    trial["calibrations"]["active"].erase(kind);
  else
    trial["calibrations"]["active"][kind] = rec.replaces;
  doc = std::move(trial);
  rec.status = "withdrawn";
  return rec;
}

nlohmann::json profileValue(const nlohmann::json& doc, const std::string& key) {
  const auto parts = splitKey(key);
  if (parts.empty()) return nullptr;
  const nlohmann::json* node = &doc;
  for (const auto& p : parts) {
    if (!node->is_object() || !node->contains(p)) return nullptr;
    node = &node->at(p);
  }
  return *node;
}

}  // namespace mtp
