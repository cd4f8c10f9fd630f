// CSV and JSON of the critical-angle experiment.
#include "sheetflow/io/critical_angle_table.hpp"

#include "sheetflow/io/csv_number.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sheetflow {

namespace {

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Summaries are for reading: 12 significant digits (the CSV keeps 17).
std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

struct Stats {
  std::size_t n = 0;
  double mean = NAN, sd = NAN;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  double sum = 0.0;
  for (const double x : v)
    if (std::isfinite(x)) {
      sum += x;
      ++s.n;
    }
  if (s.n == 0) return s;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0.0;
  for (const double x : v)
    if (std::isfinite(x)) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  return s;
}

}  // namespace

CriticalAngleRow to_row(const CriticalAngleOutcome& o) {
  CriticalAngleRow r;
  r.r2_over_r1 = o.job.r2_over_r1;
  r.gamma2_rad = o.job.gamma2_rad;
  r.seed = o.job.seed;
  r.critical_deg = o.tilt.critical_deg;
  r.failure_deg = o.tilt.failure_deg;
  r.repose_deg = o.tilt.repose_deg;
  r.slip_deg = o.slip_deg;
  r.failed = o.tilt.failed;
  r.d_n_m = o.d_n_m;
  r.factors = o.factors;
  r.holds = o.tilt.holds.size();
  r.steps = o.steps;
  r.wall_seconds = o.wall_seconds;
  return r;
}

namespace {

// The header of files written before the slip column was added; such files are still read.
const char* const kHeaderWithoutSlip =
    "r2_over_r1,gamma2_rad,gamma2_over_pi,seed,critical_angle_deg,failure_angle_deg,repose_angle_deg,failed,"
    "d_n_m,corey,mps,wadell_operational,wadell_true,krumbein,holds,steps,wall_s";

}  // namespace

std::string critical_angle_csv_header() {
  return "r2_over_r1,gamma2_rad,gamma2_over_pi,seed,critical_angle_deg,failure_angle_deg,repose_angle_deg,"
         "slip_angle_deg,failed,d_n_m,corey,mps,wadell_operational,wadell_true,krumbein,holds,steps,wall_s";
}

std::string to_csv_line(const CriticalAngleRow& r) {
  std::ostringstream o;
  o << num(r.r2_over_r1) << ',' << num(r.gamma2_rad) << ',' << num(r.gamma2_rad / std::numbers::pi) << ',' << r.seed
    << ',' << num(r.critical_deg) << ',' << num(r.failure_deg) << ',' << num(r.repose_deg) << ',' << num(r.slip_deg)
    << ',' << (r.failed ? 1 : 0)
    << ',' << num(r.d_n_m) << ',' << num(r.factors.corey) << ',' << num(r.factors.mps) << ','
    << num(r.factors.wadell_operational) << ',' << num(r.factors.wadell_true) << ',' << num(r.factors.krumbein) << ','
    << r.holds << ',' << r.steps << ',' << num(r.wall_seconds);
  return o.str();
}

std::optional<std::vector<CriticalAngleRow>> read_critical_angle_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string line;
  if (!std::getline(in, line) || (line != critical_angle_csv_header() && line != kHeaderWithoutSlip))
    throw std::runtime_error(path + ": not a critical_angle.csv of this version (header differs)");
  const bool with_slip = line == critical_angle_csv_header();
  const std::size_t columns = with_slip ? 18 : 17;
  std::vector<CriticalAngleRow> rows;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<double> v;
    std::istringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) {
      const auto x = parse_csv_number(cell);
      if (!x) throw std::runtime_error(path + ":" + std::to_string(line_no) + ": `" + cell + "` is not a number");
      v.push_back(*x);
    }
    if (v.size() != columns)
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(columns) +
                               " columns");
    // Without the slip column the later columns sit one to the left.
    if (!with_slip) v.insert(v.begin() + 7, std::numeric_limits<double>::quiet_NaN());
    CriticalAngleRow r;
    r.r2_over_r1 = v[0];
    r.gamma2_rad = v[1];
    r.seed = static_cast<std::uint64_t>(v[3]);
    r.critical_deg = v[4];
    r.failure_deg = v[5];
    r.repose_deg = v[6];
    r.slip_deg = v[7];
    r.failed = v[8] != 0.0;
    r.d_n_m = v[9];
    r.factors = {v[10], v[11], v[12], v[13], v[14]};
    r.holds = static_cast<std::size_t>(v[15]);
    r.steps = static_cast<std::uint64_t>(v[16]);
    r.wall_seconds = v[17];
    rows.push_back(r);
  }
  return rows;
}

std::string holds_csv(const TiltResult& t, double d_n) {
  std::ostringstream o;
  o << "phase,angle_deg,mean_downslope_displacement_m,mean_downslope_displacement_over_d,moved,held_s,rest_at_s\n";
  for (const HoldRecord& h : t.holds) {
    const char* phase = h.phase == HoldRecord::Phase::bracket ? "bracket"
                        : h.phase == HoldRecord::Phase::refine ? "refine"
                                                               : "repose";
    o << phase << ',' << num(h.angle_deg) << ',' << num(h.mean_displacement_m) << ',' << num(h.mean_displacement_m / d_n)
      << ',' << (h.moved ? 1 : 0) << ',' << num(h.held_s) << ',' << num(h.rest_at_s) << '\n';
  }
  return o.str();
}

std::string critical_angle_summary_json(const std::vector<CriticalAngleRow>& rows) {
  std::vector<std::pair<double, double>> shapes;
  for (const auto& r : rows) {
    const std::pair<double, double> key{r.r2_over_r1, r.gamma2_rad};
    bool seen = false;
    for (const auto& s : shapes) seen = seen || s == key;
    if (!seen) shapes.push_back(key);
  }
  std::ostringstream o;
  o << "{\n  \"shapes\": [";
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    std::vector<double> crit, rep, slip;
    const CriticalAngleRow* any = nullptr;
    std::size_t not_failed = 0;
    for (const auto& r : rows) {
      if (r.r2_over_r1 != shapes[k].first || r.gamma2_rad != shapes[k].second) continue;
      any = &r;
      crit.push_back(r.failed ? r.critical_deg : NAN);
      rep.push_back(r.repose_deg);
      slip.push_back(r.slip_deg);
      not_failed += !r.failed;
    }
    const Stats c = stats(crit), p = stats(rep), sl = stats(slip);
    o << (k ? "," : "") << "\n    {\"r2_over_r1\": " << json_num(shapes[k].first)
      << ", \"gamma2_rad\": " << json_num(shapes[k].second)
      << ", \"gamma2_over_pi\": " << json_num(shapes[k].second / std::numbers::pi)
      << ", \"sphere\": " << (shapes[k].second == 0.0 ? "true" : "false") << ", \"corey\": " << json_num(any->factors.corey)
      << ", \"krumbein\": " << json_num(any->factors.krumbein) << ", \"d_n_m\": " << json_num(any->d_n_m)
      << ",\n     \"critical_angle_deg\": {\"n\": " << c.n << ", \"mean\": " << json_num(c.mean)
      << ", \"sd\": " << json_num(c.sd) << "}, \"repose_angle_deg\": {\"n\": " << p.n
      << ", \"mean\": " << json_num(p.mean) << ", \"sd\": " << json_num(p.sd) << "}, \"slip_angle_deg\": {\"n\": "
      << sl.n << ", \"mean\": " << json_num(sl.mean) << ", \"sd\": " << json_num(sl.sd)
      << "}, \"repeats_without_failure\": "
      << not_failed << "}";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

}  // namespace sheetflow
