// libFuzzer target: arbitrary bytes → ProfileCodec::parseText → decode → encode → decode. Contract
// under test: hostile profile text is refused with a ConfigError (depth-limited parse, plausible
// ranges), never a crash, hang or other exception; and a profile that decodes comes back the same
// after encode (the round trip writes back exactly what it read).
// Seed corpus: tests/fuzz/corpus/profile_codec/.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mtp/io/ProfileCodec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mtp::Setup first;
  try {
    first = mtp::ProfileCodec::decodeOrThrow(mtp::ProfileCodec::parseText(text, "fuzz.json"));
  } catch (const mtp::ConfigError&) {
    return 0;
  }
  const auto again = mtp::ProfileCodec::decode(mtp::ProfileCodec::encode(first));
  if (!again.ok()) std::abort();  // encode wrote something decode refuses
  const mtp::Setup& s = *again;
  if (!(s.camera == first.camera && s.lcd == first.lcd && s.target == first.target && s.stage == first.stage &&
        s.controller == first.controller && s.safety == first.safety && s.hardware == first.hardware &&
        s.calibrations == first.calibrations))
    std::abort();  // the round trip changed a value
  return 0;
}
