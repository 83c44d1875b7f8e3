// libFuzzer target: arbitrary bytes → JSON → mtp::parseSetup. Contract under test: malformed or
// wrongly typed setups throw ConfigError (or nlohmann's parse error at the JSON layer), never crash.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "mtp/io/ConfigError.h"
#include "mtp/io/Setup.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return 0;
  try {
    const mtp::Setup s = mtp::parseSetup(doc);
    (void)mtp::toJson(s);
  } catch (const mtp::ConfigError&) {
  }
  return 0;
}
