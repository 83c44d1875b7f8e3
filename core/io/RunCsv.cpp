// CSV export of run time series (units in every header, C locale numbers). The ticks table carries
// the predictor error ē (eq. 6.16–6.18) per axis as the loop computed it; an empty cell where it was
// not computed (hardware, encoder feedback, schema-1 files).
#include "mtp/io/RunCsv.h"

#include "mtp/io/IoErrc.h"
#include "mtp/io/RunReport.h"

namespace mtp {
namespace {

/// A plain decimal number ("-1.5", "+2e-3"), which a spreadsheet reads as a number, not a formula.
bool plainNumber(const std::string& s) {
  std::size_t used = 0;
  try {
    (void)std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && s.find_first_not_of("+-.0123456789eE") == std::string::npos;
}

}  // namespace

std::string csvTextCell(const std::string& text) {
  std::string s = text;
  // Spreadsheet formula injection: a cell starting with = + - @ (or a tab / CR, which some
  // spreadsheets skip before looking) is run as a formula. A leading apostrophe keeps it text.
  if (!s.empty() && std::string("=+-@\t\r").find(s.front()) != std::string::npos && !plainNumber(s)) s = "'" + s;
  // Quotes a cell holding a separator, quote or line break (RFC 4180).
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}

bool parseRunCsvTable(const std::string& name, RunCsvTable& out) {
  if (name == "auto")
    out = RunCsvTable::Auto;
  else if (name == "ticks")
    out = RunCsvTable::Ticks;
  else if (name == "frames")
    out = RunCsvTable::Frames;
  else if (name == "targets")
    out = RunCsvTable::Targets;
  else if (name == "events")
    out = RunCsvTable::Events;
  else
    return false;
  return true;
}

Result<long long> writeRunCsv(const RunFileReader& run, RunCsvTable table, std::ostream& out) {
  if (table == RunCsvTable::Auto) table = run.summary().samples > 0 ? RunCsvTable::Ticks : RunCsvTable::Frames;
  long long rows = 0;
  auto num = [&](double v) { out << ',' << formatExact(v); };
  switch (table) {
    case RunCsvTable::Ticks: {
      out << "t [s]";
      for (const char* a : {"x", "y"}) {
        for (const char* q : {"desired [µm]", "reference [µm]", "model [µm]", "measured [µm]", "correction [µm]",
                              "feedback [µm]", "voltage [V]", "encoder [µm]", "true [µm]", "predictor_error [µm]"}) {
          out << ',' << a << '_' << q;
        }
      }
      out << ",theta_measured [rad],theta_true [rad],quality [1]\n";
      // Streamed: memory does not grow with the run's length.
      auto read = run.forEachTick([&](const TickRecord& t) {
        out << formatExact(t.t_s);
        for (int a = 0; a < 2; ++a) {
          const AxisTick& x = t.axis(a);
          for (double v : {x.desired_um, x.reference_um, x.model_um, x.measured_um, x.correction_um, x.feedback_um,
                           x.voltage_v, x.encoder_um, x.true_um, x.predictor_error_um}) {
            num(v);
          }
        }
        num(t.theta_measured_rad);
        num(t.theta_true_rad);
        num(t.quality);
        out << '\n';
        ++rows;
        return static_cast<bool>(out);
      });
      if (!read.ok()) return read.error();
      break;
    }
    case RunCsvTable::Frames: {
      // The estimator's σ and covariance last (empty where not recorded: schema ≤ 2, or a method
      // without one), so the older columns keep their places.
      out << "t [s],ready_t [s],ok [bool],x [px],y [px],theta [rad],x [µm],y [µm],quality [1],residual [px],"
             "iterations [count],error [code],sigma_x [µm],sigma_y [µm],sigma_theta [rad],cov_xx [px²],"
             "cov_xy [px²],cov_xtheta [px·rad],cov_yy [px²],cov_ytheta [px·rad],cov_thetatheta [rad²]\n";
      auto read = run.forEachFrame([&](const FrameRecord& f) {
        out << formatExact(f.t_s);
        num(f.ready_t_s);
        out << ',' << (f.ok ? 1 : 0);
        for (double v : {f.x_px, f.y_px, f.theta_rad, f.x_um, f.y_um, f.quality, f.residual_px}) num(v);
        out << ',' << f.iterations << ',' << csvTextCell(f.error);
        for (double v : {f.sigma_x_um, f.sigma_y_um, f.sigma_theta_rad}) num(v);
        for (double v : f.cov_px) num(v);
        out << '\n';
        ++rows;
        return static_cast<bool>(out);
      });
      if (!read.ok()) return read.error();
      break;
    }
    case RunCsvTable::Targets: {
      auto targets = run.targets();
      if (!targets.ok()) return targets.error();
      out << "t [s],stripe_index [stripe],row_index [row],x [µm],y [µm],theta [rad],fine_x [µm],fine_y [µm],"
             "offset_code [code]\n";
      for (const TargetRecord& t : *targets) {
        out << formatExact(t.t_s) << ',' << t.stripe_index << ',' << t.row_index;
        for (double v : {t.x_um, t.y_um, t.theta_rad, t.fine_x_um, t.fine_y_um}) num(v);
        out << ',' << t.offset_code << '\n';
        ++rows;
      }
      break;
    }
    case RunCsvTable::Events:
    case RunCsvTable::Auto: {
      auto events = run.events();
      if (!events.ok()) return events.error();
      out << "t [s],kind [name],text [text]\n";
      for (const EventRecord& e : *events) {
        out << formatExact(e.t_s) << ',' << csvTextCell(e.kind) << ',' << csvTextCell(e.text) << '\n';
        ++rows;
      }
      break;
    }
  }
  out.flush();
  if (!out) return Error{IoErrc::OutputWrite, "the CSV stream failed after " + std::to_string(rows) + " rows"};
  return rows;
}

}  // namespace mtp
