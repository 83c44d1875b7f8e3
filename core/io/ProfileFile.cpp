#include "mtp/io/ProfileFile.h"

#include <fstream>
#include <random>
#include <system_error>

#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileCodec.h"

namespace mtp {

LoadedProfile parseProfile(nlohmann::json doc) {
  LoadedProfile p;
  p.setup = ProfileCodec::decodeOrThrow(std::move(doc), &p.migration);
  return p;
}

LoadedProfile loadProfile(const std::filesystem::path& file) {
  LoadedProfile p;
  p.setup = ProfileCodec::load(file, &p.migration);
  return p;
}

LoadedProfile defaultProfile() { return parseProfile(ProfileCodec::encode(defaultSetup())); }

void saveProfile(const std::filesystem::path& file, const nlohmann::json& doc) {
  LoadedProfile p = parseProfile(doc);  // refuse to write something we could not read back
  const std::string text = ProfileCodec::encode(p.setup).dump(2) + "\n";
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
