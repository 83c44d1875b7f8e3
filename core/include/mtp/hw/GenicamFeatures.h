#pragma once
// What the Camera dialog shows of a GenICam camera: the features the run sets (exposure, gain,
// region of interest, frame rate, pixel format, trigger), each with its current value and the
// camera's own limits, as read by AravisCamera::features(). Plain values, no Aravis.

#include <string>
#include <vector>

namespace mtp {

/// A numeric feature: value and limits as the camera states them (value ∈ [min, max], and
/// (value − min) a multiple of `increment` when increment > 0).
struct GenicamNumber {
  bool available = false;  ///< the camera has the feature (and it is readable)
  std::string feature;     ///< its GenICam name, e.g. "ExposureTime", "ExposureTimeAbs", "Gain", "GainRaw"
  double value = 0, min = 0, max = 0;
  double increment = 0;  ///< 0: any value in [min, max]
  std::string unit;      ///< "µs", "Hz", "px"; the camera's own for gain ("dB"; "" for a raw gain)
  bool operator==(const GenicamNumber&) const = default;
};

/// An enumerated feature: its value and the entries the camera offers now.
struct GenicamChoice {
  bool available = false;
  std::string feature;
  std::string value;
  std::vector<std::string> entries;
  bool operator==(const GenicamChoice&) const = default;
};

/// The camera's identity and the features of the Camera dialog.
struct GenicamFeatures {
  std::string vendor, model, serial;
  GenicamNumber exposureUs;                       ///< µs
  GenicamNumber gain;                             ///< in `gain.unit`
  GenicamNumber frameRateHz;                      ///< free-run frame rate, Hz
  GenicamNumber roiX, roiY, roiWidth, roiHeight;  ///< px; the offsets' limits follow the current size
  /// PixelFormat: every entry the camera offers (the run takes Mono8/10/12/16 only).
  GenicamChoice pixelFormat;
  /// The trigger as GenicamSource writes it: "free", "software", or a line ("Line0", …); the
  /// entries are "free" and the camera's trigger sources ("software" for its Software source).
  GenicamChoice trigger;
  bool operator==(const GenicamFeatures&) const = default;
};

}  // namespace mtp
