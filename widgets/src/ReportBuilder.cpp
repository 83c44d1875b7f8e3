// buildRunReport(): the report model of a run, by run kind (see ReportBuilder.h).
#include "mtp/widgets/ReportBuilder.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "mtp/analysis/Iso2302.h"
#include "mtp/analysis/Statistics.h"
#include "mtp/calib/CalibErrc.h"
#include "mtp/widgets/DecimatedRows.h"
#include "mtp/widgets/TrajectoryDigest.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxPlotPoints = 4000;

// ---- statistics: chapter-4 statistics come from mtp/analysis/Statistics.h; NaN when undefined.

double mean(const std::vector<double>& v) {
  return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// σ with n − 1 (analysis' describeSample); NaN for fewer than two samples.
double stddev(const std::vector<double>& v) {
  auto s = describeSample(v);
  return s.ok() ? s->stddev : kNaN;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

struct Fit {
  double slope = kNaN, intercept = kNaN, r = kNaN;
};

/// Least-squares line (analysis' linearRegression); NaN when undefined.
Fit regression(const std::vector<double>& x, const std::vector<double>& y) {
  auto r = linearRegression(x, y);
  if (!r.ok()) return {};
  return {r->slope, r->intercept, r->r};
}

/// Normal probability plot (analysis' normalProbabilityPlot, Blom positions).
struct NormalPlot {
  std::vector<double> data, z;
  double r = kNaN;
};
NormalPlot normalPlot(const std::vector<double>& v) {
  NormalPlot p;
  auto np = normalProbabilityPlot(v);
  if (!np.ok()) return p;
  p.data = np->sorted;
  p.z = np->z;
  p.r = np->correlation;
  return p;
}

// ---- formatting

std::string fx(double v, int d) { return formatFixed(v, d); }

std::string jsonValue(const nlohmann::json& j) {
  if (j.is_number_float()) return formatExact(j.get<double>());
  if (j.is_string()) return j.get<std::string>();
  return j.dump();
}

/// Leaves of a JSON object as (dotted key, value) rows.
void flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::vector<std::string>>& rows,
             std::size_t limit) {
  if (rows.size() >= limit) return;
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), rows, limit);
  } else {
    std::string v = jsonValue(j);
    if (v.size() > 90) v = v.substr(0, 87) + "...";
    rows.push_back({prefix, v});
  }
}

ReportSeries series(std::string name, const std::vector<double>& x, const std::vector<double>& y,
                    ReportSeries::Style style = ReportSeries::Style::Line, int color = 0) {
  ReportSeries s;
  s.name = std::move(name);
  s.style = style;
  s.color = color;
  const std::size_t n = std::min(x.size(), y.size());
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxPlotPoints - 1) / kMaxPlotPoints);
  for (std::size_t i = 0; i < n; i += stride) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      s.x.push_back(x[i]);
      s.y.push_back(y[i]);
    }
  }
  return s;
}

ReportPlot plot(std::string title, std::string xLabel, std::string yLabel) {
  ReportPlot p;
  p.title = std::move(title);
  p.x_label = std::move(xLabel);
  p.y_label = std::move(yLabel);
  return p;
}

/// Histogram as bars (bin centres, counts) with ~sqrt(n) bins.
ReportSeries histogram(const std::string& name, const std::vector<double>& v) {
  ReportSeries s;
  s.name = name;
  s.style = ReportSeries::Style::Bars;
  if (v.size() < 2) return s;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(v.size()))), 5, 40);
  const double w = (*hi - *lo) / bins;
  if (w <= 0) return s;
  std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
  for (double x : v) counts[static_cast<std::size_t>(std::clamp(static_cast<int>((x - *lo) / w), 0, bins - 1))] += 1;
  for (int b = 0; b < bins; ++b) {
    s.x.push_back(*lo + (b + 0.5) * w);
    s.y.push_back(counts[static_cast<std::size_t>(b)]);
  }
  return s;
}

// ---- common sections

ReportSection provenanceSection(const RunFileReader& run) {
  const RunFileSummary& s = run.summary();
  const RunProvenance& p = run.provenance();
  ReportSection sec;
  sec.title = "Run and provenance";
  sec.paragraphs.push_back("Units: positions in µm, time in s, voltages in V, angles in rad. Numbers in C locale.");
  ReportTable t;
  t.title = "Run";
  t.columns = {"Item", "Value"};
  std::string status = toString(s.status);
  if (!s.reason.empty()) status += " (" + s.reason + ")";
  std::string calib;
  for (const auto& id : p.calibration_ids) calib += (calib.empty() ? "" : ", ") + id;
  t.rows = {{"Path name", s.path_name.empty() ? "-" : s.path_name},
            {"Protocol", s.protocol.empty() ? "-" : s.protocol},
            {"Run kind", s.kind},
            {"Status", status},
            {"Start (UTC)", s.start_utc},
            {"Stop (UTC)", s.stop_utc.empty() ? "- (never closed)" : s.stop_utc},
            {"Run file", s.file},
            {"UUID", s.uuid},
            {"Program", "mtp " + p.program_version + " (" + p.git_hash + ")"},
            {"Host", p.host},
            {"Simulation", p.simulated ? "yes" : "no"},
            {"Calibrations", calib.empty() ? "-" : calib},
            {"Control ticks", std::to_string(s.samples)},
            {"Frames", std::to_string(s.frames)},
            {"Target updates", std::to_string(s.targets)},
            {"Events", std::to_string(s.events)},
            {"Schema version", std::to_string(s.schema_version)}};
  sec.tables.push_back(std::move(t));
  return sec;
}

ReportSection setupSection(const RunFileReader& run) {
  const RunProvenance& p = run.provenance();
  ReportSection sec;
  sec.title = "Set-up and controller settings";
  ReportTable setup;
  setup.title = "Optical set-up (profile)";
  setup.columns = {"Key", "Value"};
  for (const char* key : {"camera", "lcd", "optics", "target", "stage"}) {
    if (p.profile.contains(key)) flatten(p.profile[key], key, setup.rows, 60);
  }
  if (!setup.rows.empty()) sec.tables.push_back(std::move(setup));
  ReportTable ctrl;
  ctrl.title = "Controller settings (profile)";
  ctrl.columns = {"Key", "Value"};
  if (p.profile.contains("controller")) flatten(p.profile["controller"], "controller", ctrl.rows, 60);
  if (ctrl.rows.empty()) ctrl.rows.push_back({"controller", "- (not in the profile)"});
  sec.tables.push_back(std::move(ctrl));
  // What the run was made with (RunRecorder::configJson): the gains it started with, the path's
  // parameters and the estimator settings, each a table; the rest of the parameters after them.
  nlohmann::json rest = p.parameters.is_object() ? p.parameters : nlohmann::json::object();
  const nlohmann::json config = rest.contains("run_config") ? rest["run_config"] : nlohmann::json();
  rest.erase("run_config");
  auto table = [&](const std::string& title, const nlohmann::json& j, const std::string& prefix) {
    if (!j.is_object() || j.empty()) return;
    constexpr std::size_t kLimit = 120;
    ReportTable t;
    t.title = title;
    t.columns = {"Key", "Value"};
    flatten(j, prefix, t.rows, kLimit);
    if (t.rows.size() >= kLimit)
      t.rows.push_back({"(truncated)", "first " + std::to_string(kLimit) + " keys shown; the run file has them all"});
    sec.tables.push_back(std::move(t));
  };
  if (config.is_object()) {
    table("Controller gains at the start of the run (changes: see Events)",
          config.value("controller", nlohmann::json()), "");
    table("Path parameters", config.value("path", nlohmann::json()), "");
    table("Estimator and vision settings", config.value("estimator", nlohmann::json()), "");
    table("Loop settings", config.value("loop", nlohmann::json()), "");
    table("Predictor model", config.value("predictor_model", nlohmann::json()), "");
  }
  table("Run parameters", rest, "");
  return sec;
}

/// An event's text for a reader: JSON objects as "key = value; …" (nested keys dotted), other
/// text as is; at most `maxChars` characters, "…" marking a cut.
std::string readableEventText(const std::string& text, std::size_t maxChars) {
  std::string out = text;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_object()) {
    std::vector<std::vector<std::string>> rows;
    flatten(j, "", rows, 64);
    out.clear();
    for (const auto& r : rows) out += (out.empty() ? "" : "; ") + r[0] + " = " + r[1];
  }
  if (out.size() > maxChars) {
    std::size_t cut = maxChars - 3;
    while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xC0) == 0x80) --cut;  // whole UTF-8 characters
    out = out.substr(0, cut) + "...";
  }
  return out;
}

Result<ReportSection> eventsSection(const RunFileReader& run) {
  auto events = run.events();
  if (!events.ok()) return events.error();
  ReportSection sec;
  sec.title = "Events";
  constexpr std::size_t kShown = 40;
  ReportTable t;
  t.title = events->size() > kShown ? "Events (first " + std::to_string(kShown) + ")" : "Events";
  t.columns = {"t [s]", "Kind", "Text"};
  for (std::size_t i = 0; i < events->size() && i < kShown; ++i) {
    const EventRecord& e = (*events)[i];
    t.rows.push_back({fx(e.t_s, 3), e.kind, readableEventText(e.text, 160)});
  }
  if (t.rows.empty()) {
    sec.paragraphs.push_back("No events recorded.");
  } else {
    if (events->size() > kShown)
      sec.paragraphs.push_back("Showing the first " + std::to_string(kShown) + " of " + std::to_string(events->size()) +
                               " events; the whole list: mtp report " + run.summary().file +
                               " --format csv --table events --out EVENTS.csv");
    sec.tables.push_back(std::move(t));
  }
  return sec;
}

/// The actual stage position per tick: simulation truth when recorded, else the measurement.
double actual(const AxisTick& a) { return std::isfinite(a.true_um) ? a.true_um : a.measured_um; }

/// The run statistics the loop computed (RunRecorder's "run_summary" event, the last one); an
/// empty object for run files without it (older files, runs not closed).
nlohmann::json runStatistics(const std::vector<EventRecord>& events) {
  for (auto it = events.rbegin(); it != events.rend(); ++it) {
    if (it->kind != "run_summary") continue;
    auto j = nlohmann::json::parse(it->text, nullptr, false);
    if (j.is_object()) return j;
  }
  return nlohmann::json::object();
}

/// A number of the run statistics; NaN when absent or not a number.
double statistic(const nlohmann::json& stats, const char* key) {
  const auto it = stats.find(key);
  return it != stats.end() && it->is_number() ? it->get<double>() : kNaN;
}

// ---- trajectory (Fig 6.29/6.30)

Result<std::vector<ReportSection>> trajectorySections(const RunFileReader& run) {
  // One streamed pass over ticks and frames: memory does not grow with the run's length.
  TrajectoryDigest::Options opt;
  opt.expectedTicks = static_cast<std::size_t>(std::max<std::int64_t>(0, run.summary().samples));
  opt.plotPoints = kMaxPlotPoints;
  TrajectoryDigest digest(opt);
  auto readTicks = run.forEachTick([&](const TickRecord& k) {
    digest.add(k);
    return true;
  });
  if (!readTicks.ok()) return readTicks.error();
  digest.finish();
  std::size_t frames = 0;
  TrajectoryDigest::Moments delay;
  auto readFrames = run.forEachFrame([&](const FrameRecord& f) {
    ++frames;
    if (std::isfinite(f.ready_t_s)) delay.add(f.ready_t_s - f.t_s);
    return true;
  });
  if (!readFrames.ok()) return readFrames.error();
  auto eventsR = run.events();
  if (!eventsR.ok()) return eventsR.error();
  const nlohmann::json runStats = runStatistics(*eventsR);
  std::vector<ReportSection> out;
  ReportSection sec;
  sec.title = "Trajectory: desired vs actual path";
  const std::size_t n = digest.ticks();
  if (n == 0) {
    sec.paragraphs.push_back("No control ticks recorded: nothing to evaluate.");
    out.push_back(std::move(sec));
    return out;
  }
  sec.paragraphs.push_back(std::string("Path '") + run.summary().path_name + "', protocol " + run.summary().protocol +
                           ". Actual position = " +
                           (digest.truth() ? "simulated true stage position" : "vision measurement held by the loop") +
                           "; deviation = distance of the actual position from the desired path polyline, in µm.");
  const auto& devs = digest.deviations();
  std::vector<double> dev;
  dev.reserve(devs.size());
  for (const auto& d : devs) dev.push_back(d.dev_um);
  // Largest deviations, at least 0.1 s apart (the rectangles of Fig 6.30 a).
  std::vector<std::size_t> order(devs.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dev[a] > dev[b]; });
  std::vector<std::size_t> worst;
  for (std::size_t o : order) {
    if (worst.size() == 3) break;
    if (std::all_of(worst.begin(), worst.end(),
                    [&](std::size_t w) { return std::abs(devs[w].t_s - devs[o].t_s) >= 0.1; })) {
      worst.push_back(o);
    }
  }
  const auto& samples = digest.samples();
  const std::vector<double> t = samples.column(0);
  ReportPlot path = plot("Desired and actual in-plane motion (cf. Fig 6.30 a)", "X [µm]", "Y [µm]");
  path.equal_axes = true;
  path.series.push_back(series("desired", samples.column(1), samples.column(2), ReportSeries::Style::DashedLine, 0));
  path.series.push_back(series("actual", samples.column(3), samples.column(4), ReportSeries::Style::Line, 1));
  ReportTable worstT;
  worstT.title = "Largest deviations from the path (recorded commands)";
  worstT.columns = {"#", "t [s]", "X [µm]", "Y [µm]", "deviation [µm]"};
  for (std::size_t w = 0; w < worst.size(); ++w) {
    const auto& d = devs[worst[w]];
    path.marks.push_back({d.x_um, d.y_um, "#" + std::to_string(w + 1) + ": " + fx(d.dev_um, 1) + " µm"});
    worstT.rows.push_back({std::to_string(w + 1), fx(d.t_s, 3), fx(d.x_um, 1), fx(d.y_um, 1), fx(d.dev_um, 2)});
  }
  sec.plots.push_back(std::move(path));

  // Deviation statistics.
  std::vector<double> sorted = dev;
  std::sort(sorted.begin(), sorted.end());
  const double p95 =
      sorted.empty() ? kNaN : sorted[static_cast<std::size_t>(0.95 * static_cast<double>(sorted.size() - 1))];
  const double duration = digest.lastT() - digest.firstT();
  ReportTable stats;
  stats.title = "Deviation statistics";
  stats.columns = {"Quantity", "Value", "Unit"};
  // Max and RMS deviation are the run statistics the loop computed (RunStatistics: true position,
  // jog offset removed, against the plan near its own time, until the run finished) — the figures
  // the workbench and `mtp simulate` show. Files without them fall back to the recorded commands.
  const double statMax = statistic(runStats, "max_dev_um"), statRms = statistic(runStats, "rms_dev_um");
  const bool haveStats = std::isfinite(statMax) && std::isfinite(statRms);
  if (haveStats) {
    stats.rows = {{"path deviation, max (run statistics)", fx(statMax, 2), "µm"},
                  {"path deviation, RMS (run statistics)", fx(statRms, 2), "µm"}};
    const double settle = statistic(runStats, "settle_dev_um");
    if (std::isfinite(settle))
      stats.rows.push_back({"deviation after the path's end, while settling, max", fx(settle, 2), "µm"});
  } else {
    stats.rows = {
        {"path deviation, max (from the recorded commands; no run statistics in the file)",
         fx(sorted.empty() ? kNaN : sorted.back(), 2), "µm"},
        {"path deviation, RMS (from the recorded commands; no run statistics in the file)", fx(rms(dev), 2), "µm"}};
  }
  const bool havePe = digest.predictorX().n > 0;
  const auto peCell = [&](double v) { return havePe ? fx(v, 3) : std::string("not recorded"); };
  const std::string peUnit = havePe ? "µm" : "";
  stats.rows.insert(
      stats.rows.end(),
      {{"path deviation from the recorded commands, mean", fx(mean(dev), 2), "µm"},
       {"path deviation from the recorded commands, 95th percentile", fx(p95, 2), "µm"},
       {"following error X (actual − desired), max |e|", fx(digest.followingX().maxAbsOrNaN(), 2), "µm"},
       {"following error X, RMS", fx(digest.followingX().rms(), 2), "µm"},
       {"following error Y, max |e|", fx(digest.followingY().maxAbsOrNaN(), 2), "µm"},
       {"following error Y, RMS", fx(digest.followingY().rms(), 2), "µm"},
       {"predictor error ē, RMS (planar, eq. 6.16–6.18)", peCell(digest.predictorPlanarRms()), peUnit},
       {"predictor error ē X, RMS", peCell(digest.predictorX().rms()), peUnit},
       {"predictor error ē Y, RMS", peCell(digest.predictorY().rms()), peUnit},
       {"duration", fx(duration, 3), "s"},
       {"control rate", fx(n > 1 ? static_cast<double>(n - 1) / duration : kNaN, 1), "Hz"},
       {"vision feedback rate", fx(duration > 0 ? static_cast<double>(frames) / duration : kNaN, 3), "Hz"}});
  if (delay.n > 0) stats.rows.push_back({"vision delay (ready − exposure), mean", fx(delay.mean(), 4), "s"});
  sec.tables.push_back(std::move(stats));
  sec.tables.push_back(std::move(worstT));
  out.push_back(std::move(sec));

  // Velocity, predictor error, voltage.
  ReportSection dyn;
  dyn.title = "Velocity, predictor error and control voltage";
  const auto& vel = digest.velocity();
  const std::vector<double> vt = vel.column(0);
  ReportPlot velPlot = plot("Output velocity (cf. Fig 6.30 b)", "t [s]", "velocity [µm/s]");
  velPlot.series.push_back(series("X desired", vt, vel.column(1), ReportSeries::Style::DashedLine, 0));
  velPlot.series.push_back(series("X actual", vt, vel.column(3), ReportSeries::Style::Line, 1));
  velPlot.series.push_back(series("Y desired", vt, vel.column(2), ReportSeries::Style::DashedLine, 2));
  velPlot.series.push_back(series("Y actual", vt, vel.column(4), ReportSeries::Style::Line, 3));
  dyn.plots.push_back(std::move(velPlot));
  if (!havePe) {
    dyn.paragraphs.push_back(
        "Predictor error ē not recorded in this run file (hardware run, encoder feedback, or a run file of "
        "schema version 1).");
  } else {
    const auto& pe = digest.predictorError();
    ReportPlot pePlot = plot("Predictor error ē = x̄_ideal − ŝ (eq. 6.16–6.18), LCD axes", "t [s]", "ē [µm]");
    pePlot.series.push_back(series("ē X", pe.column(0), pe.column(1), ReportSeries::Style::Line, 0));
    pePlot.series.push_back(series("ē Y", pe.column(0), pe.column(2), ReportSeries::Style::Line, 1));
    dyn.plots.push_back(std::move(pePlot));
  }
  ReportPlot volt = plot("Control voltage", "t [s]", "voltage [V]");
  volt.series.push_back(series("X", t, samples.column(5), ReportSeries::Style::Line, 0));
  volt.series.push_back(series("Y", t, samples.column(6), ReportSeries::Style::Line, 1));
  dyn.plots.push_back(std::move(volt));
  out.push_back(std::move(dyn));
  return out;
}

// ---- resolution (Table 4.5, Fig 4.15–4.17)

// The printed result of `mtp stats` (its "stats_result" event), {} when the run has none.
nlohmann::json statsResult(const RunFileReader& run) {
  auto ev = run.events();
  if (ev.ok())
    for (const auto& e : *ev)
      if (e.kind == "stats_result") return nlohmann::json::parse(e.text, nullptr, false);
  return {};
}

Result<std::vector<ReportSection>> resolutionSections(const RunFileReader& run) {
  auto framesR = run.frames();
  if (!framesR.ok()) return framesR.error();
  std::vector<double> xs, ys, ths;
  std::size_t failed = 0;
  for (const auto& f : *framesR) {
    if (!f.ok) {
      ++failed;
      continue;
    }
    xs.push_back(f.x_um);
    ys.push_back(f.y_um);
    ths.push_back(f.theta_rad);
  }
  ReportSection sec;
  sec.title = "Resolution (6σ) of the position sensor";
  sec.paragraphs.push_back(
      "Static target; every frame is estimated on its own (no averaging). Resolution r = 6σ "
      "(chapter 4, Table 4.5); LSL = μ − 3σ, USL = μ + 3σ. " +
      std::to_string(xs.size()) + " valid frames, " + std::to_string(failed) + " failed.");
  ReportTable t;
  t.title = "Experimental resolution (cf. Table 4.5)";
  t.columns = {"Axis", "N", "mean", "σ", "resolution 6σ", "LSL", "USL", "normal plot r", "unit"};
  struct Axis {
    const char* name;
    const std::vector<double>* v;
    const char* unit;
    int decimals;
  };
  std::vector<ReportPlot> plots;
  for (const Axis& a : {Axis{"X", &xs, "µm", 3}, Axis{"Y", &ys, "µm", 3}, Axis{"θ", &ths, "rad", 6}}) {
    const double m = mean(*a.v), s = stddev(*a.v);
    const NormalPlot np = normalPlot(*a.v);
    t.rows.push_back({a.name, std::to_string(a.v->size()), fx(m, a.decimals), fx(s, a.decimals + 1),
                      fx(6 * s, a.decimals), fx(m - 3 * s, a.decimals), fx(m + 3 * s, a.decimals), fx(np.r, 4),
                      a.unit});
    const std::string unit = a.unit;
    ReportPlot p = plot(std::string("Normal probability plot, ") + a.name + " (cf. Fig 4.15/4.17 a)",
                        std::string(a.name) + " [" + unit + "]", "z-value [1]");
    p.series.push_back(series(a.name, np.data, np.z, ReportSeries::Style::Points, 0));
    const Fit f = regression(np.data, np.z);
    if (std::isfinite(f.slope) && !np.data.empty()) {
      p.series.push_back(series("fit, r = " + fx(np.r, 4), {np.data.front(), np.data.back()},
                                {f.slope * np.data.front() + f.intercept, f.slope * np.data.back() + f.intercept},
                                ReportSeries::Style::Line, 1));
    }
    plots.push_back(std::move(p));
    ReportPlot d = plot(std::string("Distribution, ") + a.name + ": r = 6σ = " + fx(6 * s, a.decimals) + " " + unit +
                            " (cf. Fig 4.16/4.17 b)",
                        std::string(a.name) + " [" + unit + "]", "count [1]");
    d.series.push_back(histogram(a.name, *a.v));
    if (std::isfinite(s)) d.vlines = {{m - 3 * s, "LSL"}, {m, "μ"}, {m + 3 * s, "USL"}};
    plots.push_back(std::move(d));
  }
  sec.tables.push_back(std::move(t));
  sec.plots = std::move(plots);
  // The estimator's own per-frame σ (RMS over the frames), to set beside the sample's σ.
  const nlohmann::json sr = statsResult(run);
  const auto reported = [&](const char* k) {
    const auto it = sr.is_object() ? sr.find(k) : sr.end();
    return it != sr.end() && it->is_object() ? it->value("reported_sigma", kNaN) : kNaN;
  };
  if (std::isfinite(reported("x_um")))
    sec.paragraphs.push_back("σ reported per frame by the estimator (RMS): X " + fx(reported("x_um"), 4) + " µm, Y " +
                             fx(reported("y_um"), 4) + " µm, θ " + fx(reported("theta_rad"), 7) + " rad.");
  return std::vector<ReportSection>{std::move(sec)};
}

// ---- displacement (Tables 4.2/4.3, Fig 4.13)

Result<std::vector<ReportSection>> displacementSections(const RunFileReader& run) {
  auto framesR = run.frames();
  if (!framesR.ok()) return framesR.error();
  auto targetsR = run.targets();
  if (!targetsR.ok()) return targetsR.error();
  auto targets = *targetsR;
  std::stable_sort(targets.begin(), targets.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  const nlohmann::json& par = run.provenance().parameters;
  const nlohmann::json& prof = run.provenance().profile;
  std::string axis = par.value("axis", std::string());
  if (axis != "x" && axis != "y" && !targets.empty()) {
    double sx = 0, sy = 0;
    for (const auto& tg : targets) {
      sx = std::max(sx, std::abs(tg.x_um - targets.front().x_um));
      sy = std::max(sy, std::abs(tg.y_um - targets.front().y_um));
    }
    axis = sy > sx ? "y" : "x";
  }
  const bool isX = axis != "y";
  double pitch = isX ? 294.0 : 294.0;
  if (prof.contains("lcd") && prof["lcd"].is_object())
    pitch = prof["lcd"].value(isX ? "pitch_h_um" : "pitch_v_um", pitch);
  if (par.contains("pitch_um") && par["pitch_um"].is_number()) pitch = par["pitch_um"].get<double>();

  ReportSection sec;
  sec.title = std::string("Displacement test along LCD ") + (isX ? "X" : "Y");
  sec.paragraphs.push_back("Known displacement of the target on the LCD (steps of the pitch " + fx(pitch, 2) +
                           " µm) against the mean position measured by the vision sensor at each step "
                           "(cf. Tables 4.2/4.3 and Fig 4.13). Measured values relative to the first step.");
  if (targets.empty()) {
    sec.paragraphs.push_back("No target updates recorded: steps cannot be identified.");
    return std::vector<ReportSection>{std::move(sec)};
  }
  struct Step {
    std::vector<double> um, px;
  };
  std::vector<Step> steps(targets.size());
  for (const auto& f : *framesR) {
    if (!f.ok) continue;
    auto it =
        std::upper_bound(targets.begin(), targets.end(), f.t_s, [](double t, const auto& tg) { return t < tg.t_s; });
    if (it == targets.begin()) continue;
    auto& st = steps[static_cast<std::size_t>(it - targets.begin() - 1)];
    st.um.push_back(isX ? f.x_um : f.y_um);
    st.px.push_back(isX ? f.x_px : f.y_px);
  }
  ReportTable t;
  t.title = std::string(isX ? "X" : "Y") + "-coordinates at each step (cf. Table " + (isX ? "4.2" : "4.3") + ")";
  t.columns = {"step",          "known [LCD px]", "known [µm]", "measured [CCD px]",
               "measured [µm]", "error [µm]",     "σ [µm]",     "N"};
  std::vector<double> known, measured;
  const double t0 = isX ? targets.front().x_um : targets.front().y_um;
  double m0 = kNaN, p0 = kNaN;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].um.empty()) continue;
    const double mu = mean(steps[k].um), mp = mean(steps[k].px);
    if (!std::isfinite(m0)) {
      m0 = mu;
      p0 = mp;
    }
    const double kn = (isX ? targets[k].x_um : targets[k].y_um) - t0;
    known.push_back(kn);
    measured.push_back(mu - m0);
    t.rows.push_back({std::to_string(k), fx(kn / pitch, 3), fx(kn, 2), fx(mp - p0, 3), fx(mu - m0, 2),
                      fx(mu - m0 - kn, 2), fx(stddev(steps[k].um), 3), std::to_string(steps[k].um.size())});
  }
  // The estimator's own per-frame σ along the axis (RMS over each step's frames), per step.
  const nlohmann::json sr = statsResult(run);
  if (sr.is_object() && sr.contains("steps") && sr["steps"].is_array() && !sr["steps"].empty()) {
    std::string txt = "σ reported per frame by the estimator (RMS per step) [µm]:";
    for (const auto& st : sr["steps"]) txt += " " + fx(st.is_object() ? st.value("reported_sigma_um", kNaN) : kNaN, 3);
    sec.paragraphs.push_back(txt + ".");
  }
  const Fit f = regression(known, measured);
  ReportTable reg;
  reg.title = "Regression of measured on known displacement";
  reg.columns = {"Quantity", "Value", "Unit"};
  reg.rows = {{"slope", fx(f.slope, 5), "µm/µm"},
              {"intercept", fx(f.intercept, 3), "µm"},
              {"correlation coefficient r", fx(f.r, 6), "1"},
              {"steps", std::to_string(known.size()), "1"}};
  ReportPlot p = plot(std::string("Sensor vs known displacement, ") + (isX ? "X" : "Y") + " (cf. Fig 4.13)",
                      "known displacement [µm]", "measured displacement [µm]");
  p.series.push_back(series("measured", known, measured, ReportSeries::Style::Points, 0));
  if (std::isfinite(f.slope) && !known.empty()) {
    const auto [lo, hi] = std::minmax_element(known.begin(), known.end());
    p.series.push_back(series("y = " + fx(f.slope, 5) + " x + " + fx(f.intercept, 3) + ", r = " + fx(f.r, 5),
                              {*lo, *hi}, {f.slope * *lo + f.intercept, f.slope * *hi + f.intercept},
                              ReportSeries::Style::Line, 1));
  }
  sec.tables.push_back(std::move(t));
  sec.tables.push_back(std::move(reg));
  sec.plots.push_back(std::move(p));
  return std::vector<ReportSection>{std::move(sec)};
}

// ---- point to point (ISO 230-2)

struct Iso {
  std::vector<double> targets;
  std::vector<std::vector<double>> up, down;  // deviations per target
};

/// Stops of one axis, collected tick by tick (memory grows with the stops, not the ticks): dwell
/// segments of constant desired position (≥ 5 ticks); the deviation is actual − desired at the end
/// of the dwell; the approach direction is the sign of the move from the previous dwell (or the
/// start). `only` (when not empty) lists the target positions to keep (the run's
/// parameters.targets_um), so overshoot positions at reversals are not targets.
class IsoStops {
 public:
  IsoStops(int axis, const std::vector<double>& only) : axis_(axis), only_(only) {}
  void add(const TickRecord& k) {
    const double d = k.axis(axis_).desired_um;
    if (!started_) {
      prevPos_ = d;
      started_ = true;
    }
    if (length_ > 0 && d == dwell_) {
      ++length_;
    } else {
      close();
      dwell_ = d;
      length_ = 1;
    }
    lastActual_ = actual(k.axis(axis_));
  }
  /// The stops, targets ascending; call once after the last tick.
  Iso finish() {
    close();
    std::vector<std::size_t> order(iso_.targets.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return iso_.targets[a] < iso_.targets[b]; });
    Iso sorted;
    for (std::size_t o : order) {
      sorted.targets.push_back(iso_.targets[o]);
      sorted.up.push_back(iso_.up[o]);
      sorted.down.push_back(iso_.down[o]);
    }
    return sorted;
  }

 private:
  void close() {
    if (length_ < 5) return;
    const double d = dwell_;
    const bool wanted =
        only_.empty() || std::any_of(only_.begin(), only_.end(), [&](double o) { return std::abs(o - d) < 1e-3; });
    if (d != prevPos_ && wanted) {
      const long long key = std::llround(d * 1000.0);
      auto [it, added] = index_.try_emplace(key, iso_.targets.size());
      if (added) {
        iso_.targets.push_back(d);
        iso_.up.emplace_back();
        iso_.down.emplace_back();
      }
      (d > prevPos_ ? iso_.up : iso_.down)[it->second].push_back(lastActual_ - d);
    }
    prevPos_ = d;
    length_ = 0;
  }

  int axis_;
  const std::vector<double>& only_;
  bool started_ = false;
  double prevPos_ = 0, dwell_ = 0, lastActual_ = 0;
  std::size_t length_ = 0;
  std::map<long long, std::size_t> index_;  // target rounded to 1 nm → slot
  Iso iso_;
};

/// The per-target table of an ISO 230-2 evaluation (targets with `targetDecimals` digits).
ReportTable isoPerTargetTable(const Iso2302Result& r, std::string title, int targetDecimals) {
  ReportTable t;
  t.title = std::move(title);
  t.columns = {"P_i [µm]", "n↑", "n↓", "x̄↑ [µm]", "x̄↓ [µm]", "s↑ [µm]", "s↓ [µm]", "B_i [µm]", "R_i [µm]"};
  for (const Iso2302Target& g : r.targets) {
    t.rows.push_back({fx(g.targetUm, targetDecimals), std::to_string(g.nUp), std::to_string(g.nDown), fx(g.meanUp, 3),
                      fx(g.meanDown, 3), fx(g.sUp, 3), fx(g.sDown, 3), fx(g.reversal, 3), fx(g.repeat, 3)});
  }
  return t;
}

/// Adds the mean deviations x̄↑, x̄↓ with their ±2s bands (and x̄ when `bidirectional`) to `p`.
void addIsoMeanSeries(ReportPlot& p, const Iso2302Result& r, bool bidirectional) {
  std::vector<double> px, mu, md, muHi, muLo, mdHi, mdLo, mb;
  for (const Iso2302Target& g : r.targets) {
    px.push_back(g.targetUm);
    mu.push_back(g.meanUp);
    md.push_back(g.meanDown);
    mb.push_back(g.mean);
    muHi.push_back(g.meanUp + 2 * g.sUp);
    muLo.push_back(g.meanUp - 2 * g.sUp);
    mdHi.push_back(g.meanDown + 2 * g.sDown);
    mdLo.push_back(g.meanDown - 2 * g.sDown);
  }
  p.series.push_back(series("x̄↑", px, mu, ReportSeries::Style::Line, 0));
  p.series.push_back(series("x̄↑ ± 2s↑", px, muHi, ReportSeries::Style::DashedLine, 0));
  p.series.push_back(series("", px, muLo, ReportSeries::Style::DashedLine, 0));
  p.series.push_back(series("x̄↓", px, md, ReportSeries::Style::Line, 1));
  p.series.push_back(series("x̄↓ ± 2s↓", px, mdHi, ReportSeries::Style::DashedLine, 1));
  p.series.push_back(series("", px, mdLo, ReportSeries::Style::DashedLine, 1));
  if (bidirectional) p.series.push_back(series("x̄ (bidirectional)", px, mb, ReportSeries::Style::Line, 2));
}

Result<std::vector<ReportSection>> pointToPointSections(const RunFileReader& run) {
  ReportSection sec;
  sec.title = "Point-to-point positioning (ISO 230-2 style)";
  sec.paragraphs.push_back(
      "Deviation x_ij = actual − target at the end of each dwell, approach ↑ (positive) or ↓ (negative). Per target "
      "i: mean x̄↑, x̄↓, standard uncertainty s↑, s↓ (n−1), reversal B_i = x̄↑ − x̄↓, repeatability R_i = max(2s↑ + "
      "2s↓ + |B_i|, 4s↑, 4s↓). Axis: accuracy A = max(x̄ + 2s) − min(x̄ − 2s) over both directions, systematic "
      "error E = max x̄ − min x̄, mean bidirectional error M, repeatability R = max R_i, reversal B = max |B_i|. "
      "All in µm.");
  std::vector<double> only;
  const nlohmann::json& par = run.provenance().parameters;
  if (par.contains("targets_um") && par["targets_um"].is_array()) {
    for (const auto& v : par["targets_um"]) {
      if (v.is_number()) only.push_back(v.get<double>());
    }
  }
  ReportTable summary;
  summary.title = "Axis results (ISO 230-2 style)";
  summary.columns = {"Axis",   "targets", "approaches", "A [µm]", "E [µm]",     "M [µm]",
                     "R [µm]", "R↑ [µm]", "R↓ [µm]",    "B [µm]", "mean B [µm]"};
  std::vector<ReportTable> perTarget;
  std::vector<ReportPlot> plots;
  // One streamed pass over the ticks for both axes.
  IsoStops stops[2] = {IsoStops(0, only), IsoStops(1, only)};
  auto readTicks = run.forEachTick([&](const TickRecord& k) {
    stops[0].add(k);
    stops[1].add(k);
    return true;
  });
  if (!readTicks.ok()) return readTicks.error();
  for (int a = 0; a < 2; ++a) {
    const char* name = a == 0 ? "X" : "Y";
    const Iso iso = stops[a].finish();
    if (iso.targets.empty()) continue;
    // The quantities are analysis/Iso2302's (the standard's definitions, with U at k = 2).
    auto res = evaluateIso2302(Iso2302Measurements{iso.targets, iso.up, iso.down});
    if (!res.ok()) {
      sec.paragraphs.push_back(std::string("Axis ") + name + ": no ISO 230-2 quantities (" + res.error().message +
                               ").");
      continue;
    }
    const Iso2302Result& r = *res;
    std::size_t approaches = 0;
    for (const Iso2302Target& g : r.targets) approaches += static_cast<std::size_t>(g.nUp + g.nDown);
    summary.rows.push_back({name, std::to_string(r.targets.size()), std::to_string(approaches), fx(r.a.value, 3),
                            fx(r.e.value, 3), fx(r.m.value, 3), fx(r.r.value, 3), fx(r.rUp.value, 3),
                            fx(r.rDown.value, 3), fx(r.b.value, 3), fx(r.bMean.value, 3)});
    perTarget.push_back(isoPerTargetTable(r, std::string("Axis ") + name + " per target position", 3));
    ReportPlot p = plot(std::string("Positioning deviation, axis ") + name, "target position [µm]", "deviation [µm]");
    addIsoMeanSeries(p, r, false);
    plots.push_back(std::move(p));
  }
  if (summary.rows.empty()) {
    if (sec.paragraphs.size() == 1) sec.paragraphs.push_back("No dwell positions found in the control ticks.");
  } else {
    sec.tables.push_back(std::move(summary));
    for (auto& t : perTarget) sec.tables.push_back(std::move(t));
    sec.plots = std::move(plots);
  }
  return std::vector<ReportSection>{std::move(sec)};
}

// ---- ISO 230-2 bidirectional positioning test (`mtp iso230`: analysis/Iso2302)

/// A JSON array of arrays of numbers as vectors; false when it is not one.
bool readSeries(const nlohmann::json& j, std::vector<std::vector<double>>& out) {
  if (!j.is_array()) return false;
  out.clear();
  for (const auto& row : j) {
    if (!row.is_array()) return false;
    out.emplace_back();
    for (const auto& v : row) {
      if (!v.is_number()) return false;
      out.back().push_back(v.get<double>());
    }
  }
  return true;
}

Result<std::vector<ReportSection>> iso2302Sections(const RunFileReader& run) {
  using R = Result<std::vector<ReportSection>>;
  const nlohmann::json& par = run.provenance().parameters;
  const nlohmann::json rec = par.is_object() ? par.value("iso230_2", nlohmann::json()) : nlohmann::json();
  ReportSection sec;
  const std::string axis = rec.is_object() ? rec.value("axis", std::string("x")) : std::string("x");
  const std::string axisName = axis == "y" ? "Y" : "X";
  sec.title = "ISO 230-2 bidirectional positioning test, axis " + axisName;
  sec.paragraphs.push_back(
      "Deviation x_ij = measured position − target P_i at the end of each dwell (mean over its last half), "
      "approach ↑ (positive) or ↓ (negative), after an overrun beyond the end targets. Per target: x̄_i↑, x̄_i↓, "
      "s_i↑, s_i↓ (n − 1), B_i = x̄_i↑ − x̄_i↓, R_i = max(2s_i↑ + 2s_i↓ + |B_i|, 4s_i↑, 4s_i↓). Axis: E↑ = range of "
      "x̄_i↑ (E↓ alike), E = range of both, M = range of x̄_i = (x̄_i↑ + x̄_i↓)/2, R↑ = max 4s_i↑, R = max R_i, B = "
      "max |B_i|, A = max(x̄ + 2s) − min(x̄ − 2s) over both directions. U = 2u, first-order propagation at the "
      "extremal positions (analysis/Iso2302.h). All in µm.");
  if (!rec.is_object()) {
    sec.paragraphs.push_back("No ISO 230-2 record in the run parameters (the run did not finish).");
    return std::vector<ReportSection>{std::move(sec)};
  }
  Iso2302Measurements vision, truth;
  Iso2302Instrument inst;
  const nlohmann::json instJ = rec.value("instrument", nlohmann::json::object());
  inst.scaleRel = instJ.value("scale_u_rel", 0.0);
  inst.deviceUm = instJ.value("device_u_um", 0.0);
  const nlohmann::json targets = rec.value("targets_um", nlohmann::json::array());
  for (const auto& t : targets)
    if (t.is_number()) vision.targetsUm.push_back(t.get<double>());
  truth.targetsUm = vision.targetsUm;
  const nlohmann::json v = rec.value("vision", nlohmann::json::object());
  const nlohmann::json tr = rec.value("truth", nlohmann::json::object());
  if (!readSeries(v.value("up", nlohmann::json()), vision.up) ||
      !readSeries(v.value("down", nlohmann::json()), vision.down))
    return R::fail(WorkbenchErrc::ReportInput, "run file '" + run.summary().file +
                                                   "': parameters iso230_2.vision.up/down are not arrays of numbers");
  const bool haveTruth = readSeries(tr.value("up", nlohmann::json()), truth.up) &&
                         readSeries(tr.value("down", nlohmann::json()), truth.down);
  auto res = evaluateIso2302(vision, inst);
  if (!res.ok()) {
    sec.paragraphs.push_back("The deviations cannot be evaluated: " + res.error().message + ".");
    return std::vector<ReportSection>{std::move(sec)};
  }
  std::optional<Iso2302Result> resTruth;
  if (haveTruth)
    if (auto t = evaluateIso2302(truth, {}); t.ok()) resTruth = std::move(t).value();
  sec.paragraphs.push_back(
      "Measured by the vision sensor (x_ref − x̄, the position behind the measurement); "
      "instrument contributions to U: scale " +
      formatExact(inst.scaleRel) + " (relative), position " + formatExact(inst.deviceUm) + " µm. " +
      std::to_string(res->targets.size()) + " targets, " + std::to_string(res->repeats) +
      " approaches per target and direction.");
  ReportTable axisT;
  axisT.title = "Axis " + axisName + " results (ISO 230-2)";
  axisT.columns = {"Quantity", "Symbol", "Value [µm]", "U (k = 2) [µm]", "at [µm]", "simulated truth [µm]"};
  struct Row {
    const char* name;
    const char* symbol;
    Iso2302Quantity Iso2302Result::*q;
  };
  const Row rows[] = {{"accuracy", "A", &Iso2302Result::a},
                      {"unidirectional accuracy ↑", "A↑", &Iso2302Result::aUp},
                      {"unidirectional accuracy ↓", "A↓", &Iso2302Result::aDown},
                      {"systematic positional deviation", "E", &Iso2302Result::e},
                      {"unidirectional systematic deviation ↑", "E↑", &Iso2302Result::eUp},
                      {"unidirectional systematic deviation ↓", "E↓", &Iso2302Result::eDown},
                      {"mean bidirectional positional deviation", "M", &Iso2302Result::m},
                      {"repeatability", "R", &Iso2302Result::r},
                      {"unidirectional repeatability ↑", "R↑", &Iso2302Result::rUp},
                      {"unidirectional repeatability ↓", "R↓", &Iso2302Result::rDown},
                      {"reversal value", "B", &Iso2302Result::b},
                      {"mean reversal value", "B̄", &Iso2302Result::bMean}};
  for (const Row& r : rows) {
    const Iso2302Quantity& q = (*res).*(r.q);
    const std::string at = r.q == &Iso2302Result::bMean ? std::string("all")
                           : q.atUm == q.toUm           ? fx(q.atUm, 1)
                                                        : fx(q.atUm, 1) + " / " + fx(q.toUm, 1);
    axisT.rows.push_back({r.name, r.symbol, fx(q.value, 3), fx(q.expandedUm, 3), at,
                          resTruth ? fx(((*resTruth).*(r.q)).value, 3) : std::string("-")});
  }
  axisT.note = "at: target of the maximum / of the minimum for ranges (A, E, M), of the maximum for R and B.";
  ReportTable perT = isoPerTargetTable(*res, "Axis " + axisName + " per target position", 1);
  ReportPlot p = plot("Positional deviation versus target position, axis " + axisName + " (ISO 230-2)",
                      "target position P [µm]", "deviation x [µm]");
  std::vector<double> ux, uy, dxs, dys;
  for (std::size_t i = 0; i < vision.targetsUm.size(); ++i) {
    for (double x : vision.up[i]) {
      ux.push_back(vision.targetsUm[i]);
      uy.push_back(x);
    }
    for (double x : vision.down[i]) {
      dxs.push_back(vision.targetsUm[i]);
      dys.push_back(x);
    }
  }
  p.series.push_back(series("x_ij↑", ux, uy, ReportSeries::Style::Points, 0));
  p.series.push_back(series("x_ij↓", dxs, dys, ReportSeries::Style::Points, 1));
  addIsoMeanSeries(p, *res, true);
  sec.tables.push_back(std::move(axisT));
  sec.tables.push_back(std::move(perT));
  sec.plots.push_back(std::move(p));
  return std::vector<ReportSection>{std::move(sec)};
}

// ---- calibration (results with uncertainty, checks, operator and environment)

/// `v` to `sig` significant digits, C locale; "n/a" for NaN, "∞" for infinity.
std::string sigDigits(double v, int sig) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "∞" : "-∞";
  if (v == 0) return "0";
  const int mag = static_cast<int>(std::floor(std::log10(std::abs(v))));
  if (mag >= -4 && mag < 7) return fx(v, std::max(0, sig - 1 - mag));
  std::array<char, 64> buf{};
  auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::scientific, sig - 1);
  return res.ec == std::errc() ? std::string(buf.data(), res.ptr) : std::string("n/a");
}

/// Decimals that show `u` with two significant digits (GUM 7.2.6), for the value beside it.
int decimalsOf(double u) {
  if (!std::isfinite(u) || u <= 0) return -1;
  return std::max(0, 1 - static_cast<int>(std::floor(std::log10(u))));
}

/// The procedure's headline numbers: the last "calibration_result" event, else the run parameters.
nlohmann::json calibrationResultJson(const RunFileReader& run, const std::vector<EventRecord>& events) {
  for (auto it = events.rbegin(); it != events.rend(); ++it) {
    if (it->kind != "calibration_result") continue;
    auto j = nlohmann::json::parse(it->text, nullptr, false);
    if (j.is_object()) return j;
  }
  nlohmann::json j = run.provenance().parameters.is_object() ? run.provenance().parameters : nlohmann::json::object();
  for (const char* k : {"calibration", "source", "settings", "conditions", "proposed_profile_values"}) j.erase(k);
  return j;
}

Result<std::vector<ReportSection>> calibrationSections(const RunFileReader& run, const ReportOptions& options) {
  auto eventsR = run.events();
  if (!eventsR.ok()) return eventsR.error();
  const nlohmann::json& par = run.provenance().parameters;
  const std::string kind =
      par.is_object() ? par.value("calibration", run.summary().path_name) : run.summary().path_name;
  std::vector<ReportSection> out;
  ReportSection res;
  res.title = "Calibration results: " + kind;
  res.paragraphs.push_back(
      "u: standard uncertainty; U = k·u, k = 2 (≈ 95 % coverage for a normal distribution, GUM 6.3). Where u is "
      "undetermined the spread of the individual samples is shown in its own column: it is not the uncertainty of "
      "the mean. Values are rounded to the decimal place of U's second significant digit.");
  if (run.summary().status != RunStatus::Success) {
    res.paragraphs.push_back("The calibration did not finish (status " + toString(run.summary().status) +
                             (run.summary().reason.empty() ? std::string() : ", " + run.summary().reason) +
                             "): no results.");
  } else {
    auto results = calibrationResults(kind, calibrationResultJson(run, *eventsR), run.provenance().profile);
    if (!results.ok() && results.error().code != CalibErrc::CalibrationKind) return results.error();
    if (!results.ok()) {
      res.paragraphs.push_back(results.error().message + ".");
    } else {
      ReportTable values;
      values.title = "Values with uncertainty";
      values.columns = {"Quantity", "Value", "u", "U (k = 2)", "Unit", "Spread of the samples", "Uncertainty basis"};
      for (const CalibrationValue& v : results->values) {
        const int d = decimalsOf(v.expandedUncertainty());
        const bool haveU = d >= 0;
        values.rows.push_back({v.name, haveU ? fx(v.value, d) : sigDigits(v.value, 7),
                               haveU ? sigDigits(v.standardUncertainty, 2) : std::string("-"),
                               haveU ? sigDigits(v.expandedUncertainty(), 2) : std::string("-"), v.unit,
                               std::isfinite(v.spread) ? sigDigits(v.spread, 3) + " (" + v.spreadLabel + ")" : "-",
                               v.uncertaintyBasis});
      }
      res.tables.push_back(std::move(values));
      ReportTable checks;
      checks.title = "Checks against stated tolerances";
      checks.columns = {"Check", "Measured", "Tolerance", "Unit", "Verdict", "Tolerance from", "Note"};
      for (const CalibrationCheck& c : results->checks) {
        checks.rows.push_back({c.tolerance.name, sigDigits(c.measured, 4),
                               (c.tolerance.relation == ">=" ? "≥ " : "≤ ") + sigDigits(c.tolerance.limit, 4),
                               c.tolerance.unit, toString(c.verdict), c.tolerance.source, c.note});
      }
      checks.note = "Tolerances: the profile's calibration_tolerances." + kind +
                    ".<key> where given, else the workbench defaults.";
      res.tables.push_back(std::move(checks));
      res.paragraphs.push_back("Overall verdict: " + toString(results->overall()) + ".");
    }
  }
  std::vector<std::string> summary;
  for (const auto& e : *eventsR)
    if (e.kind == "info") summary.push_back(e.text);
  if (!summary.empty()) {
    ReportTable t;
    t.title = "Procedure summary";
    t.columns = {"Line"};
    for (auto& l : summary) t.rows.push_back({l});
    res.tables.push_back(std::move(t));
  }
  out.push_back(std::move(res));

  const CalibrationConditions c = mergeConditions(
      calibrationConditionsFromJson(par.is_object() ? par.value("conditions", nlohmann::json()) : nlohmann::json()),
      options.conditions);
  ReportSection env;
  env.title = "Operator and environment";
  ReportTable t;
  t.title = "Conditions of the measurement";
  t.columns = {"Item", "Value"};
  const std::string none = "- (not entered)";
  t.rows = {{"Operator", c.operatorName.empty() ? none : c.operatorName},
            {"Ambient temperature [°C]", std::isfinite(c.temperatureC) ? fx(c.temperatureC, 1) : none},
            {"Notes", c.notes.empty() ? none : c.notes}};
  env.tables.push_back(std::move(t));
  out.push_back(std::move(env));
  return out;
}

// ---- anything else: time series

Result<std::vector<ReportSection>> genericSections(const RunFileReader& run) {
  // Streamed and decimated: memory does not grow with the run's length.
  const auto stride = [](std::int64_t count) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::max<std::int64_t>(0, count)) / kMaxPlotPoints);
  };
  DecimatedRows<5> ticks(kMaxPlotPoints, stride(run.summary().samples));  // t, desired x/y, actual x/y
  auto readTicks = run.forEachTick([&](const TickRecord& k) {
    ticks.add({k.t_s, k.x.desired_um, k.y.desired_um, actual(k.x), actual(k.y)});
    return true;
  });
  if (!readTicks.ok()) return readTicks.error();
  DecimatedRows<3> frames(kMaxPlotPoints, stride(run.summary().frames));  // t, x, y of valid frames
  auto readFrames = run.forEachFrame([&](const FrameRecord& f) {
    if (f.ok) frames.add({f.t_s, f.x_um, f.y_um});
    return true;
  });
  if (!readFrames.ok()) return readFrames.error();
  ReportSection sec;
  sec.title = "Time series";
  if (!ticks.rows().empty()) {
    const std::vector<double> t = ticks.column(0);
    for (int a = 0; a < 2; ++a) {
      const std::string name = a == 0 ? "X" : "Y";
      ReportPlot p = plot("Axis " + name + ": desired and actual position", "t [s]", name + " [µm]");
      p.series.push_back(series("desired", t, ticks.column(1 + a), ReportSeries::Style::DashedLine, 0));
      p.series.push_back(series("actual", t, ticks.column(3 + a), ReportSeries::Style::Line, 1));
      sec.plots.push_back(std::move(p));
    }
  }
  if (!frames.rows().empty()) {
    const std::vector<double> t = frames.column(0);
    ReportPlot p = plot("Vision measurements", "t [s]", "position [µm]");
    p.series.push_back(series("x", t, frames.column(1), ReportSeries::Style::Points, 0));
    p.series.push_back(series("y", t, frames.column(2), ReportSeries::Style::Points, 1));
    sec.plots.push_back(std::move(p));
  }
  if (sec.plots.empty()) sec.paragraphs.push_back("No time series recorded.");
  return std::vector<ReportSection>{std::move(sec)};
}

}  // namespace

Result<RunReport> buildRunReport(const RunFileReader& run, const ReportOptions& options) {
  const RunFileSummary& s = run.summary();
  RunReport r;
  static const std::map<std::string, std::string> kTitles = {
      {"trajectory", "Trajectory run report"},      {"resolution", "Resolution test report"},
      {"displacement", "Displacement test report"}, {"point_to_point", "Point-to-point positioning report"},
      {"calibration", "Calibration report"},        {"iso230_2", "ISO 230-2 positioning test report"}};
  const auto it = kTitles.find(s.kind);
  r.title = it != kTitles.end() ? it->second : "Run report (" + s.kind + ")";
  r.subtitle = "MTP Workbench — path '" + (s.path_name.empty() ? std::string("-") : s.path_name) + "', protocol " +
               (s.protocol.empty() ? std::string("-") : s.protocol) + ", status " + toString(s.status) + ", " +
               s.start_utc;
  r.sections.push_back(provenanceSection(run));
  Result<std::vector<ReportSection>> body = s.kind == "trajectory"       ? trajectorySections(run)
                                            : s.kind == "resolution"     ? resolutionSections(run)
                                            : s.kind == "displacement"   ? displacementSections(run)
                                            : s.kind == "point_to_point" ? pointToPointSections(run)
                                            : s.kind == "calibration"    ? calibrationSections(run, options)
                                            : s.kind == "iso230_2"       ? iso2302Sections(run)
                                                                         : genericSections(run);
  if (!body.ok()) return body.error();
  for (auto& sec : *body) r.sections.push_back(std::move(sec));
  r.sections.push_back(setupSection(run));
  auto ev = eventsSection(run);
  if (!ev.ok()) return ev.error();
  r.sections.push_back(std::move(*ev));
  return r;
}

}  // namespace mtp
