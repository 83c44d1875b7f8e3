#include "mtp/io/Setup.h"

#include "mtp/io/ProfileCodec.h"

namespace mtp {

Setup parseSetup(const nlohmann::json& doc) { return ProfileCodec::decodeOrThrow(doc); }

Setup loadSetup(const std::filesystem::path& file) { return ProfileCodec::load(file); }

nlohmann::json toJson(const Setup& s) { return ProfileCodec::encode(s); }

Setup defaultSetup() { return ProfileCodec::decodeOrThrow(ProfileCodec::encode(Setup{})); }

}  // namespace mtp
