#pragma once
// The estimators' tests over ../shared/data/estimation: each rendered frame of one folder with its
// ground truth (FRAME.png + FRAME.json), estimated and scored as score_estimates.py does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mtp/vision/FrameInput.h"

/// Position error of every frame in `dir`: est.estimate(frame) must succeed; `check(estimate,
/// truth, path)` adds the test's own checks. Returns {count, RMS px, max px}; count 0 = no frames.
struct SharedFrameScore {
  int n = 0;
  double rmsPx = 0, maxPx = 0;
};

template <typename Estimator, typename Check>
SharedFrameScore scoreSharedFrames(const std::filesystem::path& dir, Estimator& est, Check&& check) {
  SharedFrameScore s;
  double se = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".png") continue;
    std::ifstream in(std::filesystem::path(e.path()).replace_extension(".json"));
    const auto truth = nlohmann::json::parse(in);
    auto img = mtp::readGray8(e.path());
    if (!img.ok()) {
      ADD_FAILURE() << e.path() << ": " << img.error().message;
      continue;
    }
    auto r = est.estimate(*img);
    if (!r.ok()) {
      ADD_FAILURE() << e.path() << ": " << r.error().message;
      continue;
    }
    const double d =
        std::hypot(r->xPx - truth["x_px"].template get<double>(), r->yPx - truth["y_px"].template get<double>());
    se += d * d;
    s.maxPx = std::max(s.maxPx, d);
    check(*r, truth, e.path());
    ++s.n;
  }
  if (s.n > 0) s.rmsPx = std::sqrt(se / s.n);
  return s;
}
