// buildRunReport(): the report model of a run, by run kind (see ReportBuilder.h).
#include "mtp/widgets/ReportBuilder.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>

#include "mtp/analysis/Statistics.h"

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

double maxAbs(const std::vector<double>& v) {
  double m = v.empty() ? kNaN : 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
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
  auto ticksR = run.ticks();
  if (!ticksR.ok()) return ticksR.error();
  auto framesR = run.frames();
  if (!framesR.ok()) return framesR.error();
  auto eventsR = run.events();
  if (!eventsR.ok()) return eventsR.error();
  const nlohmann::json runStats = runStatistics(*eventsR);
  const auto& ticks = *ticksR;
  std::vector<ReportSection> out;
  ReportSection sec;
  sec.title = "Trajectory: desired vs actual path";
  if (ticks.empty()) {
    sec.paragraphs.push_back("No control ticks recorded: nothing to evaluate.");
    out.push_back(std::move(sec));
    return out;
  }
  const bool truth = std::isfinite(ticks.front().x.true_um);
  sec.paragraphs.push_back(
      std::string("Path '") + run.summary().path_name + "', protocol " + run.summary().protocol +
      ". Actual position = " + (truth ? "simulated true stage position" : "vision measurement held by the loop") +
      "; deviation = distance of the actual position from the desired path polyline, in µm.");
  const std::size_t n = ticks.size();
  std::vector<double> t(n), dx(n), dy(n), ax(n), ay(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = ticks[i].t_s;
    dx[i] = ticks[i].x.desired_um;
    dy[i] = ticks[i].y.desired_um;
    ax[i] = actual(ticks[i].x);
    ay[i] = actual(ticks[i].y);
  }
  // Desired polyline without repeated points; poly index of each tick for a windowed search.
  std::vector<double> px, py;
  std::vector<std::size_t> polyOf(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (px.empty() || dx[i] != px.back() || dy[i] != py.back()) {
      px.push_back(dx[i]);
      py.push_back(dy[i]);
    }
    polyOf[i] = px.size() - 1;
  }
  auto segDist = [&](std::size_t k, double x, double y) {
    if (k + 1 >= px.size()) return std::hypot(x - px[k], y - py[k]);
    const double ux = px[k + 1] - px[k], uy = py[k + 1] - py[k];
    const double l2 = ux * ux + uy * uy;
    const double s = l2 > 0 ? std::clamp(((x - px[k]) * ux + (y - py[k]) * uy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(x - px[k] - s * ux, y - py[k] - s * uy);
  };
  constexpr std::size_t kWindow = 600;  // polyline points searched either side of the tick's own
  const std::size_t stride = std::max<std::size_t>(1, n / 20000);
  std::vector<double> dev, devT;
  std::vector<std::size_t> devIdx;
  for (std::size_t i = 0; i < n; i += stride) {
    const std::size_t k0 = polyOf[i] > kWindow ? polyOf[i] - kWindow : 0;
    const std::size_t k1 = std::min(px.size() - 1, polyOf[i] + kWindow);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = k0; k <= k1; ++k) best = std::min(best, segDist(k, ax[i], ay[i]));
    if (!std::isfinite(best)) continue;
    dev.push_back(best);
    devT.push_back(t[i]);
    devIdx.push_back(i);
  }
  // Largest deviations, at least 0.1 s apart (the rectangles of Fig 6.30 a).
  std::vector<std::size_t> order(dev.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dev[a] > dev[b]; });
  std::vector<std::size_t> worst;
  for (std::size_t o : order) {
    if (worst.size() == 3) break;
    if (std::all_of(worst.begin(), worst.end(), [&](std::size_t w) { return std::abs(devT[w] - devT[o]) >= 0.1; })) {
      worst.push_back(o);
    }
  }
  ReportPlot path = plot("Desired and actual in-plane motion (cf. Fig 6.30 a)", "X [µm]", "Y [µm]");
  path.equal_axes = true;
  path.series.push_back(series("desired", dx, dy, ReportSeries::Style::DashedLine, 0));
  path.series.push_back(series("actual", ax, ay, ReportSeries::Style::Line, 1));
  ReportTable worstT;
  worstT.title = "Largest deviations from the path (recorded commands)";
  worstT.columns = {"#", "t [s]", "X [µm]", "Y [µm]", "deviation [µm]"};
  for (std::size_t w = 0; w < worst.size(); ++w) {
    const std::size_t i = devIdx[worst[w]];
    path.marks.push_back({ax[i], ay[i], "#" + std::to_string(w + 1) + ": " + fx(dev[worst[w]], 1) + " µm"});
    worstT.rows.push_back({std::to_string(w + 1), fx(t[i], 3), fx(ax[i], 1), fx(ay[i], 1), fx(dev[worst[w]], 2)});
  }
  sec.plots.push_back(std::move(path));

  // Deviation statistics.
  std::vector<double> ex(n), ey(n), pet, pex, pey;
  for (std::size_t i = 0; i < n; ++i) {
    ex[i] = ax[i] - dx[i];
    ey[i] = ay[i] - dy[i];
    // Predictor error ē (eq. 6.16–6.18) as the loop computed it each tick; ticks without it
    // (hardware, encoder feedback, schema-1 files) are left out, never counted as 0.
    if (std::isfinite(ticks[i].x.predictor_error_um) && std::isfinite(ticks[i].y.predictor_error_um)) {
      pet.push_back(t[i]);
      pex.push_back(ticks[i].x.predictor_error_um);
      pey.push_back(ticks[i].y.predictor_error_um);
    }
  }
  std::vector<double> sorted = dev;
  std::sort(sorted.begin(), sorted.end());
  const double p95 =
      sorted.empty() ? kNaN : sorted[static_cast<std::size_t>(0.95 * static_cast<double>(sorted.size() - 1))];
  const double duration = t.back() - t.front();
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
  } else {
    stats.rows = {
        {"path deviation, max (from the recorded commands; no run statistics in the file)",
         fx(sorted.empty() ? kNaN : sorted.back(), 2), "µm"},
        {"path deviation, RMS (from the recorded commands; no run statistics in the file)", fx(rms(dev), 2), "µm"}};
  }
  stats.rows.insert(
      stats.rows.end(),
      {{"path deviation from the recorded commands, mean", fx(mean(dev), 2), "µm"},
       {"path deviation from the recorded commands, 95th percentile", fx(p95, 2), "µm"},
       {"following error X (actual − desired), max |e|", fx(maxAbs(ex), 2), "µm"},
       {"following error X, RMS", fx(rms(ex), 2), "µm"},
       {"following error Y, max |e|", fx(maxAbs(ey), 2), "µm"},
       {"following error Y, RMS", fx(rms(ey), 2), "µm"},
       {"predictor error ē, RMS (planar, eq. 6.16–6.18)",
        pex.empty() ? std::string("not recorded") : fx(predictorErrorRmsUm(ticks), 3), pex.empty() ? "" : "µm"},
       {"predictor error ē X, RMS", pex.empty() ? std::string("not recorded") : fx(rms(pex), 3),
        pex.empty() ? "" : "µm"},
       {"predictor error ē Y, RMS", pey.empty() ? std::string("not recorded") : fx(rms(pey), 3),
        pey.empty() ? "" : "µm"},
       {"duration", fx(duration, 3), "s"},
       {"control rate", fx(n > 1 ? static_cast<double>(n - 1) / duration : kNaN, 1), "Hz"},
       {"vision feedback rate", fx(duration > 0 ? static_cast<double>(framesR->size()) / duration : kNaN, 3), "Hz"}});
  std::vector<double> delays;
  for (const auto& f : *framesR) {
    if (std::isfinite(f.ready_t_s)) delays.push_back(f.ready_t_s - f.t_s);
  }
  if (!delays.empty()) stats.rows.push_back({"vision delay (ready − exposure), mean", fx(mean(delays), 4), "s"});
  sec.tables.push_back(std::move(stats));
  sec.tables.push_back(std::move(worstT));
  out.push_back(std::move(sec));

  // Velocity, predictor error, voltage.
  ReportSection dyn;
  dyn.title = "Velocity, predictor error and control voltage";
  const std::size_t h = 5;  // central difference over ±5 ticks
  std::vector<double> vt, vx, vy, vdx, vdy;
  for (std::size_t i = h; i + h < n; ++i) {
    const double dt = t[i + h] - t[i - h];
    if (dt <= 0) continue;
    vt.push_back(t[i]);
    vx.push_back((ax[i + h] - ax[i - h]) / dt);
    vy.push_back((ay[i + h] - ay[i - h]) / dt);
    vdx.push_back((dx[i + h] - dx[i - h]) / dt);
    vdy.push_back((dy[i + h] - dy[i - h]) / dt);
  }
  ReportPlot vel = plot("Output velocity (cf. Fig 6.30 b)", "t [s]", "velocity [µm/s]");
  vel.series.push_back(series("X desired", vt, vdx, ReportSeries::Style::DashedLine, 0));
  vel.series.push_back(series("X actual", vt, vx, ReportSeries::Style::Line, 1));
  vel.series.push_back(series("Y desired", vt, vdy, ReportSeries::Style::DashedLine, 2));
  vel.series.push_back(series("Y actual", vt, vy, ReportSeries::Style::Line, 3));
  dyn.plots.push_back(std::move(vel));
  if (pex.empty()) {
    dyn.paragraphs.push_back(
        "Predictor error ē not recorded in this run file (hardware run, encoder feedback, or a run file of "
        "schema version 1).");
  } else {
    ReportPlot pe = plot("Predictor error ē = x̄_ideal − ŝ (eq. 6.16–6.18), LCD axes", "t [s]", "ē [µm]");
    pe.series.push_back(series("ē X", pet, pex, ReportSeries::Style::Line, 0));
    pe.series.push_back(series("ē Y", pet, pey, ReportSeries::Style::Line, 1));
    dyn.plots.push_back(std::move(pe));
  }
  std::vector<double> vxv(n), vyv(n);
  for (std::size_t i = 0; i < n; ++i) {
    vxv[i] = ticks[i].x.voltage_v;
    vyv[i] = ticks[i].y.voltage_v;
  }
  ReportPlot volt = plot("Control voltage", "t [s]", "voltage [V]");
  volt.series.push_back(series("X", t, vxv, ReportSeries::Style::Line, 0));
  volt.series.push_back(series("Y", t, vyv, ReportSeries::Style::Line, 1));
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

/// Stops of one axis: dwell segments of constant desired position (≥ 5 ticks); the deviation is
/// actual − desired at the end of the dwell; the approach direction is the sign of the move from
/// the previous dwell (or the start). `only` (when not empty) lists the target positions to keep
/// (the run's parameters.targets_um), so overshoot positions at reversals are not targets.
Iso isoStops(const std::vector<TickRecord>& ticks, int axis, const std::vector<double>& only) {
  Iso iso;
  std::map<long long, std::size_t> index;  // target rounded to 1 nm → slot
  std::size_t i = 0;
  double prevPos = ticks.empty() ? 0 : ticks.front().axis(axis).desired_um;
  bool first = true;
  while (i < ticks.size()) {
    std::size_t j = i;
    const double d = ticks[i].axis(axis).desired_um;
    while (j + 1 < ticks.size() && ticks[j + 1].axis(axis).desired_um == d) ++j;
    if (j - i + 1 >= 5) {
      const bool moved = d != prevPos;
      if (moved || !first) {
        const bool wanted =
            only.empty() || std::any_of(only.begin(), only.end(), [&](double o) { return std::abs(o - d) < 1e-3; });
        if (moved && wanted) {
          const long long key = std::llround(d * 1000.0);
          auto [it, added] = index.try_emplace(key, iso.targets.size());
          if (added) {
            iso.targets.push_back(d);
            iso.up.emplace_back();
            iso.down.emplace_back();
          }
          const double e = actual(ticks[j].axis(axis)) - d;
          (d > prevPos ? iso.up : iso.down)[it->second].push_back(e);
        }
      }
      first = false;
      prevPos = d;
    }
    i = j + 1;
  }
  // Sort targets ascending.
  std::vector<std::size_t> order(iso.targets.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return iso.targets[a] < iso.targets[b]; });
  Iso sorted;
  for (std::size_t o : order) {
    sorted.targets.push_back(iso.targets[o]);
    sorted.up.push_back(iso.up[o]);
    sorted.down.push_back(iso.down[o]);
  }
  return sorted;
}

Result<std::vector<ReportSection>> pointToPointSections(const RunFileReader& run) {
  auto ticksR = run.ticks();
  if (!ticksR.ok()) return ticksR.error();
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
  for (int a = 0; a < 2; ++a) {
    const char* name = a == 0 ? "X" : "Y";
    const Iso iso = isoStops(*ticksR, a, only);
    if (iso.targets.empty()) continue;
    ReportTable t;
    t.title = std::string("Axis ") + name + " per target position";
    t.columns = {"target [µm]", "n↑", "n↓", "x̄↑ [µm]", "x̄↓ [µm]", "s↑ [µm]", "s↓ [µm]", "B_i [µm]", "R_i [µm]"};
    double hi = -INFINITY, lo = INFINITY, eHi = -INFINITY, eLo = INFINITY, mHi = -INFINITY, mLo = INFINITY;
    double bMax = 0, rMax = 0, ruMax = 0, rdMax = 0, bSum = 0;
    int bCount = 0;
    std::size_t approaches = 0;
    std::vector<double> tx, mu, md, muHi, muLo, mdHi, mdLo;
    for (std::size_t i = 0; i < iso.targets.size(); ++i) {
      const double xu = mean(iso.up[i]), xd = mean(iso.down[i]);
      double su = stddev(iso.up[i]), sd = stddev(iso.down[i]);
      approaches += iso.up[i].size() + iso.down[i].size();
      const double b = xu - xd;
      const double su0 = std::isfinite(su) ? su : 0.0, sd0 = std::isfinite(sd) ? sd : 0.0;
      double ri = std::max({4 * su0, 4 * sd0});
      if (std::isfinite(b)) {
        ri = std::max(ri, 2 * su0 + 2 * sd0 + std::abs(b));
        bMax = std::max(bMax, std::abs(b));
        bSum += b;
        ++bCount;
      }
      rMax = std::max(rMax, ri);
      ruMax = std::max(ruMax, 4 * su0);
      rdMax = std::max(rdMax, 4 * sd0);
      for (auto [x, s] : {std::pair{xu, su0}, std::pair{xd, sd0}}) {
        if (!std::isfinite(x)) continue;
        hi = std::max(hi, x + 2 * s);
        lo = std::min(lo, x - 2 * s);
        eHi = std::max(eHi, x);
        eLo = std::min(eLo, x);
      }
      if (std::isfinite(xu) && std::isfinite(xd)) {
        mHi = std::max(mHi, 0.5 * (xu + xd));
        mLo = std::min(mLo, 0.5 * (xu + xd));
      }
      t.rows.push_back({fx(iso.targets[i], 3), std::to_string(iso.up[i].size()), std::to_string(iso.down[i].size()),
                        fx(xu, 3), fx(xd, 3), fx(su, 3), fx(sd, 3), fx(b, 3), fx(ri, 3)});
      tx.push_back(iso.targets[i]);
      mu.push_back(xu);
      md.push_back(xd);
      muHi.push_back(xu + 2 * su0);
      muLo.push_back(xu - 2 * su0);
      mdHi.push_back(xd + 2 * sd0);
      mdLo.push_back(xd - 2 * sd0);
    }
    summary.rows.push_back({name, std::to_string(iso.targets.size()), std::to_string(approaches), fx(hi - lo, 3),
                            fx(eHi - eLo, 3), fx(mHi - mLo, 3), fx(rMax, 3), fx(ruMax, 3), fx(rdMax, 3), fx(bMax, 3),
                            fx(bCount ? bSum / bCount : kNaN, 3)});
    perTarget.push_back(std::move(t));
    ReportPlot p = plot(std::string("Positioning deviation, axis ") + name, "target position [µm]", "deviation [µm]");
    p.series.push_back(series("x̄↑", tx, mu, ReportSeries::Style::Line, 0));
    p.series.push_back(series("x̄↑ ± 2s↑", tx, muHi, ReportSeries::Style::DashedLine, 0));
    p.series.push_back(series("", tx, muLo, ReportSeries::Style::DashedLine, 0));
    p.series.push_back(series("x̄↓", tx, md, ReportSeries::Style::Line, 1));
    p.series.push_back(series("x̄↓ ± 2s↓", tx, mdHi, ReportSeries::Style::DashedLine, 1));
    p.series.push_back(series("", tx, mdLo, ReportSeries::Style::DashedLine, 1));
    plots.push_back(std::move(p));
  }
  if (summary.rows.empty()) {
    sec.paragraphs.push_back("No dwell positions found in the control ticks.");
  } else {
    sec.tables.push_back(std::move(summary));
    for (auto& t : perTarget) sec.tables.push_back(std::move(t));
    sec.plots = std::move(plots);
  }
  return std::vector<ReportSection>{std::move(sec)};
}

// ---- anything else: time series

Result<std::vector<ReportSection>> genericSections(const RunFileReader& run) {
  auto ticksR = run.ticks();
  if (!ticksR.ok()) return ticksR.error();
  auto framesR = run.frames();
  if (!framesR.ok()) return framesR.error();
  ReportSection sec;
  sec.title = "Time series";
  for (int a = 0; a < 2 && !ticksR->empty(); ++a) {
    std::vector<double> t, d, x;
    for (const auto& k : *ticksR) {
      t.push_back(k.t_s);
      d.push_back(k.axis(a).desired_um);
      x.push_back(actual(k.axis(a)));
    }
    const std::string name = a == 0 ? "X" : "Y";
    ReportPlot p = plot("Axis " + name + ": desired and actual position", "t [s]", name + " [µm]");
    p.series.push_back(series("desired", t, d, ReportSeries::Style::DashedLine, 0));
    p.series.push_back(series("actual", t, x, ReportSeries::Style::Line, 1));
    sec.plots.push_back(std::move(p));
  }
  if (!framesR->empty()) {
    std::vector<double> t, x, y;
    for (const auto& f : *framesR) {
      if (!f.ok) continue;
      t.push_back(f.t_s);
      x.push_back(f.x_um);
      y.push_back(f.y_um);
    }
    ReportPlot p = plot("Vision measurements", "t [s]", "position [µm]");
    p.series.push_back(series("x", t, x, ReportSeries::Style::Points, 0));
    p.series.push_back(series("y", t, y, ReportSeries::Style::Points, 1));
    sec.plots.push_back(std::move(p));
  }
  if (sec.plots.empty()) sec.paragraphs.push_back("No time series recorded.");
  return std::vector<ReportSection>{std::move(sec)};
}

}  // namespace

Result<RunReport> buildRunReport(const RunFileReader& run) {
  const RunFileSummary& s = run.summary();
  RunReport r;
  static const std::map<std::string, std::string> kTitles = {{"trajectory", "Trajectory run report"},
                                                             {"resolution", "Resolution test report"},
                                                             {"displacement", "Displacement test report"},
                                                             {"point_to_point", "Point-to-point positioning report"}};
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
