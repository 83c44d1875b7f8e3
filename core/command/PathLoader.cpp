#include "mtp/command/PathLoader.h"
#include "mtp/command/CommandErrc.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <vector>

namespace mtp {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool parseNumber(const std::string& s, double& out) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  const char* first = t.data();
  if (*first == '+') ++first;
  const auto r = std::from_chars(first, t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(out);
}

// 'c' as text (built without operator+(string, char), which trips GCC 12's -Wrestrict).
std::string quoted(char c) {
  std::string s(3, '\'');
  s[1] = c;
  return s;
}

Error lineError(CommandErrc code, const std::string& name, int line, const std::string& what) {
  return Error{code, name + ": line " + std::to_string(line) + ": " + what};
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The limits a line must keep before its samples are generated: end point (x, y) within the
// travel from the origin, end time within the duration, the plan's points (`points` after the
// line, as a double so a huge count cannot overflow) within the count. Empty when they hold.
std::optional<std::string> overBudget(const PathLimits& lim, double x, double y, double endT, double points) {
  if (!(std::abs(x) <= lim.travelXUm))
    return "X " + num(x) + " µm is beyond the travel limit " + num(lim.travelXUm) + " µm";
  if (!(std::abs(y) <= lim.travelYUm))
    return "Y " + num(y) + " µm is beyond the travel limit " + num(lim.travelYUm) + " µm";
  if (!(endT <= lim.maxDurationS))
    return "the path would last " + num(endT) + " s, over the limit " + num(lim.maxDurationS) + " s";
  if (!(points <= static_cast<double>(lim.maxPoints)))
    return "the path would have " + num(points) + " points, over the limit " + std::to_string(lim.maxPoints);
  return std::nullopt;
}

}  // namespace

Result<PathPlan> parsePathCsv(const std::string& text, const std::string& name, const PathLimits& limits) {
  PathPlan plan{name, {}};
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  bool sawData = false;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (trim(line).empty()) continue;
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    double first = 0;
    if (!sawData && !parseNumber(cols[0], first)) continue;  // header line
    sawData = true;
    if (cols.size() < 3 || cols.size() > 4)
      return lineError(CommandErrc::PathCsv, name, lineNo,
                       "expected 3 or 4 columns (t_s, x_um, y_um[, theta_rad]), got " + std::to_string(cols.size()));
    double v[4] = {0, 0, 0, 0};
    static const char* kNames[] = {"t_s", "x_um", "y_um", "theta_rad"};
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (!parseNumber(cols[i], v[i]))
        return lineError(CommandErrc::PathCsv, name, lineNo,
                         std::string("column ") + kNames[i] + " is not a number: '" + trim(cols[i]) + "'");
    if (!plan.points.empty() && v[0] <= plan.points.back().tS)
      return lineError(CommandErrc::PathCsv, name, lineNo, "t_s must increase strictly");
    const PathPoint& p0 = plan.points.empty() ? PathPoint{v[0], v[1], v[2], v[3]} : plan.points.front();
    if (auto over =
            overBudget(limits, v[1] - p0.xUm, v[2] - p0.yUm, v[0] - p0.tS, static_cast<double>(plan.points.size() + 1)))
      return lineError(CommandErrc::PathCsv, name, lineNo, *over);
    plan.points.push_back({v[0], v[1], v[2], v[3]});
  }
  if (plan.points.empty()) return Error{CommandErrc::PathCsv, name + ": no data rows"};
  return plan;
}

Result<PathPlan> parseGcode(const std::string& text, const std::string& name, double rapidUmS, double sampleDtS,
                            const PathLimits& limits) {
  if (!(rapidUmS > 0) || !(sampleDtS > 0))
    return Error{CommandErrc::Gcode, name + ": rapid speed and sample step must be > 0"};
  PathPlan plan{name, {PathPoint{}}};
  bool metric = true, absolute = true;
  int motion = -1;     // modal 0..3
  double feedUmS = 0;  // from F
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  // Samples of a move, `minSamples` at least; the limits are checked before any is generated.
  auto samples = [&](double dur, double minSamples) { return std::max(minSamples, std::ceil(dur / sampleDtS)); };
  auto check = [&](double x, double y, double dur, double n) -> std::optional<Error> {
    const double points = static_cast<double>(plan.points.size()) + n;
    if (auto over = overBudget(limits, x, y, plan.points.back().tS + dur, points))
      return lineError(CommandErrc::Gcode, name, lineNo, *over);
    return std::nullopt;
  };
  auto push = [&](double x, double y, double dur) {
    const PathPoint a = plan.points.back();
    const int n = static_cast<int>(samples(dur, 1));
    for (int i = 1; i <= n; ++i) {
      const double w = static_cast<double>(i) / n;
      plan.points.push_back({a.tS + w * dur, a.xUm + w * (x - a.xUm), a.yUm + w * (y - a.yUm), a.thetaRad});
    }
  };
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string line;
    int paren = 0;
    for (char ch : raw) {  // strip ( ... ) and ; comments
      if (ch == ';') break;
      if (ch == '(') {
        ++paren;
        continue;
      }
      if (ch == ')') {
        paren = std::max(0, paren - 1);
        continue;
      }
      if (paren == 0) line += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    }
    // Words: letter + number.
    std::map<char, double> words;
    std::vector<int> gcodes;
    std::size_t i = 0;
    while (i < line.size()) {
      if (std::isspace(static_cast<unsigned char>(line[i]))) {
        ++i;
        continue;
      }
      const char letter = line[i];
      if (!std::isalpha(static_cast<unsigned char>(letter)))
        return lineError(CommandErrc::Gcode, name, lineNo, "unexpected character " + quoted(letter));
      std::size_t j = i + 1;
      while (j < line.size() && (std::isdigit(static_cast<unsigned char>(line[j])) || line[j] == '.' ||
                                 line[j] == '-' || line[j] == '+' || line[j] == ' '))
        ++j;
      double v = 0;
      std::string num = line.substr(i + 1, j - i - 1);
      num.erase(std::remove(num.begin(), num.end(), ' '), num.end());
      if (!parseNumber(num, v))
        return lineError(CommandErrc::Gcode, name, lineNo, "bad number after " + quoted(letter));
      if (letter == 'G')
        gcodes.push_back(static_cast<int>(std::lround(v * 10)));
      else if (letter == 'N') {
      } else if (std::string("XYIJFPR").find(letter) != std::string::npos)
        words[letter] = v;
      else if (letter == 'M') {
      } else
        return lineError(CommandErrc::Gcode, name, lineNo, "unsupported word " + quoted(letter));
      i = j;
    }
    bool dwell = false;
    for (int g : gcodes) {
      switch (g) {
        case 0:
        case 10:
        case 20:
        case 30:
          motion = g / 10;
          break;
        case 40:
          dwell = true;
          break;
        case 200:
          metric = false;
          break;
        case 210:
          metric = true;
          break;
        case 900:
          absolute = true;
          break;
        case 910:
          absolute = false;
          break;
        default: {
          std::ostringstream os;
          os << "unsupported G code G" << g / 10;
          if (g % 10) os << '.' << g % 10;
          return lineError(CommandErrc::Gcode, name, lineNo, os.str());
        }
      }
    }
    const double unitUm = metric ? 1000.0 : 25400.0;
    if (words.count('F')) {
      if (words['F'] <= 0) return lineError(CommandErrc::Gcode, name, lineNo, "F must be positive");
      feedUmS = words['F'] * unitUm / 60.0;
    }
    if (dwell) {
      if (!words.count('P') || words['P'] < 0)
        return lineError(CommandErrc::Gcode, name, lineNo, "G4 needs P<seconds> ≥ 0");
      PathPoint p = plan.points.back();
      if (auto e = check(p.xUm, p.yUm, std::max(words['P'], 1e-6), 1)) return *e;
      p.tS += std::max(words['P'], 1e-6);
      plan.points.push_back(p);
      continue;
    }
    if (!words.count('X') && !words.count('Y')) continue;
    if (motion < 0)
      return lineError(CommandErrc::Gcode, name, lineNo, "coordinates without a motion mode (G0/G1/G2/G3)");
    const PathPoint a = plan.points.back();
    double x = a.xUm, y = a.yUm;
    if (words.count('X')) x = absolute ? words['X'] * unitUm : a.xUm + words['X'] * unitUm;
    if (words.count('Y')) y = absolute ? words['Y'] * unitUm : a.yUm + words['Y'] * unitUm;
    if (motion == 0 || motion == 1) {
      if (motion == 1 && feedUmS <= 0) return lineError(CommandErrc::Gcode, name, lineNo, "feed motion without F");
      const double dur = std::max(std::hypot(x - a.xUm, y - a.yUm) / (motion == 0 ? rapidUmS : feedUmS), sampleDtS);
      if (auto e = check(x, y, dur, samples(dur, 1))) return *e;
      push(x, y, dur);
      continue;
    }
    if (feedUmS <= 0) return lineError(CommandErrc::Gcode, name, lineNo, "feed motion without F");
    // Arcs (G2 clockwise, G3 counter-clockwise in the XY plane, centre = start + (I, J)).
    if (!words.count('I') && !words.count('J'))
      return lineError(CommandErrc::Gcode, name, lineNo, "arc without I/J (R form not supported)");
    const double cx = a.xUm + words['I'] * unitUm, cy = a.yUm + words['J'] * unitUm;
    const double r0 = std::hypot(a.xUm - cx, a.yUm - cy), r1 = std::hypot(x - cx, y - cy);
    if (r0 <= 0 || std::abs(r0 - r1) > std::max(1.0, 1e-3 * r0))
      return lineError(
          CommandErrc::Gcode, name, lineNo,
          "arc end point is not on the circle (radius " + std::to_string(r0) + " vs " + std::to_string(r1) + " µm)");
    const double a0 = std::atan2(a.yUm - cy, a.xUm - cx);
    double sweep = std::atan2(y - cy, x - cx) - a0;
    if (motion == 2) {
      while (sweep >= 0) sweep -= 2 * std::numbers::pi;
    } else {
      while (sweep <= 0) sweep += 2 * std::numbers::pi;
    }
    const double dur = std::max(std::abs(sweep) * r0 / feedUmS, sampleDtS);
    // The whole circle must stay within the travel, not only its end point.
    if (auto e = check(std::abs(cx) + r0, std::abs(cy) + r0, dur, samples(dur, 4))) return *e;
    const int n = static_cast<int>(samples(dur, 4));
    for (int k = 1; k <= n; ++k) {
      const double w = static_cast<double>(k) / n;
      const double ang = a0 + w * sweep;
      const double rr = r0 + w * (r1 - r0);
      plan.points.push_back({a.tS + w * dur, cx + rr * std::cos(ang), cy + rr * std::sin(ang), a.thetaRad});
    }
    plan.points.back().xUm = x;
    plan.points.back().yUm = y;
  }
  if (plan.points.size() < 2) return Error{CommandErrc::Gcode, name + ": no motion"};
  return plan;
}

Result<PathPlan> loadPathFile(const std::filesystem::path& file, const PathLimits& limits) {
  std::ifstream f(file, std::ios::binary);
  if (!f) return Error{CommandErrc::PathFile, "cannot read path file '" + file.string() + "'"};
  std::stringstream ss;
  ss << f.rdbuf();
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const std::string name = file.filename().string();
  if (ext == ".csv" || ext == ".txt") return parsePathCsv(ss.str(), name, limits);
  if (ext == ".nc" || ext == ".gcode" || ext == ".ngc" || ext == ".tap" || ext == ".gc")
    return parseGcode(ss.str(), name, 2000.0, 0.01, limits);
  return Error{CommandErrc::PathFile, "unknown path file type '" + ext + "' (use .csv or .nc/.gcode/.ngc/.tap)"};
}

}  // namespace mtp
