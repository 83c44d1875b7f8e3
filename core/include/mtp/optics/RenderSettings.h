#pragma once
// Photometric settings of the synthetic camera. Names follow the keys of `mtp render`'s POSE.json
// and of the reference data set's "params" (../shared/data/estimation/*/NAME.json).

#include <array>
#include <cstdint>

namespace mtp {

/// Sensor and LCD photometry for SyntheticCamera (all levels in DN of the 8-bit output).
/// Expected level of a CCD pixel: DN = black + gain · vignetting(r) · prnu(u, v) · E, with
/// E = leak + (1 − leak) · (area-weighted, PSF-blurred emission of lit stripe apertures), the
/// aperture emission of a stripe being weight(colour) · mura(stripe) · level/255. Noise: Gaussian
/// with variance readNoise² + shotDnPerE · (DN − black); the result is rounded and clipped to 0…255.
struct RenderSettings {
  int supersample = 4;       ///< S: S×S samples over each CCD pixel's footprint (area integration)
  double psfSigmaPx = 0.8;   ///< Gaussian optics blur σ, image px (0 = none)
  double gainDn = 400.0;     ///< DN of a pixel fully covered by a lit aperture of weight 1 (255)
  double blackDn = 5.0;      ///< black level, DN
  double readNoiseDn = 3.0;  ///< read noise σ, DN
  double shotDnPerE = 0.25;  ///< DN per photo-electron (shot noise variance = this · signal DN)
  std::array<double, 3> stripeWeights{0.85, 1.0, 0.7};  ///< monochrome response × brightness of R, G, B
  double blackLeak = 0.003;    ///< emission of a dark LCD area, fraction of a full lit aperture
  double vignetting = 0.1;     ///< relative fall-off at the image corner: 1 − v·r²/r_corner²
  double prnu = 0.005;         ///< photo-response non-uniformity, σ of the per-pixel gain
  std::uint64_t prnuSeed = 1;  ///< seed of the PRNU pattern (fixed per sensor)
  double lcdMura = 0.02;       ///< σ of the per-stripe LCD brightness factor (fixed per panel)
  std::uint64_t muraSeed = 1;  ///< seed of the mura pattern
  /// K: the PSF acts on a grid K× finer than the pixels, before the pixel integration (clamped to
  /// 1…S). Worst line-centroid bias over sub-pixel phases (1.8 px wide line, σ 0.8, S 4): K = 1
  /// 0.038 px, K = 2 0.014 px, K = S 0.0024 px; cost ≈ 3.5 / 6.7 / 23 ms per 640×480 cross-hairs frame.
  /// Default 1 (blur after pixel integration, fastest; the frames other tests were tuned on).
  int blurGrid = 1;
  bool keepExpected = false;  ///< also return the noiseless expected level (CV_32F) in RenderedFrame

  /// No noise, no PRNU, no mura, no vignetting (for geometric tests).
  static RenderSettings noiseless() {
    RenderSettings s;
    s.readNoiseDn = 0;
    s.shotDnPerE = 0;
    s.prnu = 0;
    s.lcdMura = 0;
    s.vignetting = 0;
    return s;
  }
  bool operator==(const RenderSettings&) const = default;
};

}  // namespace mtp
