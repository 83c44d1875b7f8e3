// `mtp margins --num N0,N1,... --den D0,D1,... [--kp K] [--delay T]`: gain and phase margins of
// L(s) = K·N(s)/D(s)·e^{−sT} (coefficients highest power first), delay evaluated exactly.
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/analysis/Margins.h"

namespace mtp::cli {
namespace {

std::vector<double> parseCoefficients(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      throw UsageError(what + ": '" + item +
                       "' is not a number (expected comma-separated coefficients, highest power first)");
    out.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

Runner setup(CLI::App& sub) {
  auto num = std::make_shared<std::string>();
  auto den = std::make_shared<std::string>();
  auto kp = std::make_shared<double>(1.0);
  auto delay = std::make_shared<double>(0.0);
  sub.add_option("--num", *num, "numerator coefficients N0,N1,... (highest power first)")->required();
  sub.add_option("--den", *den, "denominator coefficients D0,D1,... (highest power first)")->required();
  sub.add_option("--kp", *kp, "loop gain K (default 1)");
  sub.add_option("--delay", *delay, "pure delay T in s (default 0)");
  return [=] {
    TransferFunction tf{parseCoefficients(*num, "--num"), parseCoefficients(*den, "--den"), *kp, *delay};
    const Result<TransferFunction> v = validated(tf);
    if (!v) throw UsageError(v.error().message);
    const Result<Margins> m = computeMargins(*v);
    if (!m) throw UsageError(m.error().message);
    nlohmann::json out;
    out["gain_crossover_rad_s"] = orNull(m->gainCrossoverRadS);
    out["phase_margin_deg"] = orNull(m->phaseMarginDeg);
    out["phase_crossover_rad_s"] = orNull(m->phaseCrossoverRadS);
    out["gain_margin_db"] = orNull(m->gainMarginDb);
    out["kp"] = *kp;
    out["delay_s"] = *delay;
    printJsonLine(out);
    return 0;
  };
}

const bool kRegistered =
    registerCommand({"margins", "Gain/phase margins of K·N(s)/D(s)·exp(-sT), exact delay", &setup});

}  // namespace
}  // namespace mtp::cli
