// final_state.csv: a header of box and time, then one row per body at full precision.
#include "sheetflow/io/state_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/csv_number.hpp"

namespace sheetflow {

namespace {

// v3: the angular momentum as the integrator carries it (the world frame for I1 = I2: every grain); v2: in every
// body's frame.
constexpr const char* kVersionLine = "# sheetflow state v3";
constexpr const char* kVersion2Line = "# sheetflow state v2";
constexpr const char* kColumns =
    "r1_m,r2_m,gamma2_rad,density_kg_per_m3,frozen,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_per_s,vy_m_per_s,vz_m_per_s,"
    "wx_rad_per_s,wy_rad_per_s,wz_rad_per_s,Lx_kg_m2_per_s,Ly_kg_m2_per_s,Lz_kg_m2_per_s";
constexpr const char* kVersion2Columns =
    "r1_m,r2_m,gamma2_rad,density_kg_per_m3,frozen,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_per_s,vy_m_per_s,vz_m_per_s,"
    "wx_rad_per_s,wy_rad_per_s,wz_rad_per_s,Lx_body_kg_m2_per_s,Ly_body_kg_m2_per_s,Lz_body_kg_m2_per_s";
constexpr std::size_t kColumnCount = 21;

}  // namespace

std::vector<BodyRecord> body_records(const World& w) {
  std::vector<BodyRecord> out;
  const auto& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const ShapeRecord& s = w.shapes[b.shape[i]];
    out.push_back({s.r1, s.r2, s.gamma2, s.density, b.frozen(i), b.position[i], b.velocity[i], b.angular_velocity[i],
                   b.orientation[i], b.angular_momentum[i]});
  }
  return out;
}

void write_state_file(const std::string& path, const World& w) {
  std::ostringstream o;
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  o << kVersionLine << '\n';
  o << "# box_lo_m," << num(w.box.lo.x) << ',' << num(w.box.lo.y) << ',' << num(w.box.lo.z) << '\n';
  o << "# box_hi_m," << num(w.box.hi.x) << ',' << num(w.box.hi.y) << ',' << num(w.box.hi.z) << '\n';
  o << "# time_s," << num(w.time) << '\n';
  o << kColumns << '\n';
  for (const BodyRecord& r : body_records(w)) {
    o << num(r.r1_m) << ',' << num(r.r2_m) << ',' << num(r.gamma2_rad) << ',' << num(r.density_kg_per_m3) << ','
      << (r.frozen ? 1 : 0);
    for (const Vec3& v : {r.position_m}) o << ',' << num(v.x) << ',' << num(v.y) << ',' << num(v.z);
    o << ',' << num(r.orientation.w) << ',' << num(r.orientation.x) << ',' << num(r.orientation.y) << ','
      << num(r.orientation.z);
    for (const Vec3& v : {r.velocity_m_per_s, r.angular_velocity_rad_per_s, r.angular_momentum})
      o << ',' << num(v.x) << ',' << num(v.y) << ',' << num(v.z);
    o << '\n';
  }
  write_file_atomically(path, o.str());
}

StateFile read_state_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the state file");
  StateFile s;
  std::string line;
  std::size_t line_no = 0;
  bool version_ok = false, version2 = false, header = false, have_lo = false, have_hi = false;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + (line_no > 0 ? ":" + std::to_string(line_no) : std::string()) + ": " + what);
  };
  auto parse_numbers = [&](const std::string& text, std::vector<double>& out) {
    out.clear();
    std::istringstream ss(text);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto v = parse_csv_number(cell);
      if (!v) fail("`" + cell + "` is not a number");
      if (!std::isfinite(*v)) fail("non-finite value `" + cell + "`");
      out.push_back(*v);
    }
  };
  std::vector<double> v;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line == kVersionLine || line == kVersion2Line) {
      version_ok = true;
      version2 = line == kVersion2Line;
      continue;
    }
    if (line.rfind("# box_lo_m,", 0) == 0 || line.rfind("# box_hi_m,", 0) == 0 || line.rfind("# time_s,", 0) == 0) {
      const auto comma = line.find(',');
      parse_numbers(line.substr(comma + 1), v);
      if (line[6] == 'l' || line[6] == 'h') {
        if (v.size() != 3) fail("box corner needs three numbers");
        (line[6] == 'l' ? s.box.lo : s.box.hi) = {v[0], v[1], v[2]};
        (line[6] == 'l' ? have_lo : have_hi) = true;
      } else {
        if (v.size() != 1) fail("time needs one number");
        s.time_s = v[0];
      }
      continue;
    }
    if (line[0] == '#') continue;
    if (!version_ok) fail("not a sheetflow state file of this version (first line must be `" + std::string(kVersionLine) + "`)");
    if (!header) {
      const char* columns = version2 ? kVersion2Columns : kColumns;
      if (line != columns) fail("unexpected columns; expected " + std::string(columns));
      header = true;
      continue;
    }
    parse_numbers(line, v);
    if (v.size() != kColumnCount)
      fail("expected " + std::to_string(kColumnCount) + " values, got " + std::to_string(v.size()));
    BodyRecord r;
    r.r1_m = v[0];
    r.r2_m = v[1];
    r.gamma2_rad = v[2];
    r.density_kg_per_m3 = v[3];
    r.frozen = v[4] != 0.0;
    r.position_m = {v[5], v[6], v[7]};
    r.orientation = {v[8], v[9], v[10], v[11]};
    r.velocity_m_per_s = {v[12], v[13], v[14]};
    r.angular_velocity_rad_per_s = {v[15], v[16], v[17]};
    r.angular_momentum = {v[18], v[19], v[20]};
    r.angular_momentum_in_body_frame = version2;
    s.bodies.push_back(r);
  }
  if (!version_ok || !header || !have_lo || !have_hi) {
    line_no = 0;
    fail("incomplete state file (missing version line, box or column header)");
  }
  if (s.bodies.empty()) fail("the state file holds no bodies");
  return s;
}

}  // namespace sheetflow
