#pragma once
// Error codes of the analysis routines (statistics, transfer functions, ISO 230-2) (DESIGN.md "Errors"). Each value's
// stable snake_case name is what JSON output and logs carry (Error::name()); the message says the rest.

#include "mtp/base/ErrorCode.h"

namespace mtp {

/// Error codes of the analysis routines (statistics, transfer functions, ISO 230-2).
enum class AnalysisErrc {
  BadTransferFunction = 1,
  ConstantSample,
  Iso230Input,
  NotFinite,
  TooFewSamples,
};

template <>
struct ErrcTable<AnalysisErrc> {
  static constexpr const char* kArea = "analysis";
  static constexpr ErrcName<AnalysisErrc> kNames[] = {
      {AnalysisErrc::BadTransferFunction, "bad_transfer_function"},
      {AnalysisErrc::ConstantSample, "constant_sample"},
      {AnalysisErrc::Iso230Input, "iso230_input"},
      {AnalysisErrc::NotFinite, "not_finite"},
      {AnalysisErrc::TooFewSamples, "too_few_samples"},
  };
};

static_assert(errcTableIsValid<AnalysisErrc>());

}  // namespace mtp
