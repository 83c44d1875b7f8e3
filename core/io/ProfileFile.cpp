#include "mtp/io/ProfileFile.h"

#include <fstream>
#include <random>
#include <system_error>

#include "mtp/io/ConfigError.h"
#include "mtp/io/JsonDepthLimit.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/ProfileHardware.h"

namespace mtp {

LoadedProfile parseProfile(nlohmann::json doc) {
  LoadedProfile p;
  p.migration = migrateProfile(doc);
  (void)calibrationHistory(doc);  // validates; throws ConfigError naming the key
  (void)activeCalibrations(doc);
  (void)hardwareConfig(doc);  // "hardware" section syntax
  p.setup = parseSetup(doc);
  return p;
}

LoadedProfile loadProfile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError("", "cannot open profile '" + file.string() + "'");
  nlohmann::json doc = parseJsonDepthLimited(in, file.string());  // nesting limited before any recursion
  return parseProfile(std::move(doc));
}

LoadedProfile defaultProfile() { return parseProfile(defaultSetup().document); }

void saveProfile(const std::filesystem::path& file, const nlohmann::json& doc) {
  LoadedProfile p = parseProfile(doc);  // refuse to write something we could not read back
  const std::string text = p.setup.document.dump(2) + "\n";
  std::random_device rd;
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  std::string tmpName = file.filename().string();
  tmpName.append(".tmp").append(std::to_string(rd() % 1000000));
  const std::filesystem::path tmp = dir / tmpName.insert(0, 1, '.');
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw ConfigError("", "cannot write profile '" + file.string() + "' (cannot create " + tmp.string() + ")");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw ConfigError("", "cannot write profile '" + file.string() + "' (write failed)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    throw ConfigError("", "cannot write profile '" + file.string() + "': " + ec.message());
  }
}

}  // namespace mtp
