// HDF5 snapshots of a run (layout: docs/OUTPUTS.md) and their XDMF description for ParaView.
#include "sheetflow/io/snapshot_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/fault_injection.hpp"
#include "sheetflow/io/growing_file.hpp"
#include "sheetflow/io/hdf5_handle.hpp"

namespace sheetflow {

namespace {

constexpr const char* kFormat = "sheetflow snapshots";
constexpr std::int64_t kFormatVersion = 1;

// The growing datasets, in the order they are created and copied.
struct Growing {
  const char* name;
  hid_t type;
  int per_item;        // values per body, ball or slab (0: one value per frame)
  char items;          // 'b' bodies, 'n' balls, 's' slabs, 'f' one per frame
  const char* units;
  const char* description;
};

const std::vector<Growing>& growing_sets() {
  static const std::vector<Growing> sets{
      {"time", H5T_NATIVE_DOUBLE, 0, 'f', "s", "simulated time of the frame"},
      {"step", H5T_NATIVE_UINT64, 0, 'f', "1", "time steps since the run began"},
      {"bodies/position", H5T_NATIVE_DOUBLE, 3, 'b', "m", "centre of mass, wrapped into the periodic box"},
      {"bodies/orientation", H5T_NATIVE_DOUBLE, 4, 'b', "1", "unit quaternion (w, x, y, z), body to world"},
      {"bodies/velocity", H5T_NATIVE_DOUBLE, 3, 'b', "m/s", "velocity of the centre of mass"},
      {"bodies/angular_velocity", H5T_NATIVE_DOUBLE, 3, 'b', "rad/s", "angular velocity, world frame"},
      {"balls/position", H5T_NATIVE_DOUBLE, 3, 'n', "m", "ball centre, wrapped into the periodic box"},
      {"balls/velocity", H5T_NATIVE_DOUBLE, 3, 'n', "m/s", "velocity of the ball centre, v + omega x r"},
      {"fluid/velocity", H5T_NATIVE_DOUBLE, 1, 's', "m/s", "fluid velocity u of each slab"},
      {"fluid/solid_fraction", H5T_NATIVE_DOUBLE, 1, 's', "1", "grain volume fraction c of each slab"},
      {"fluid/eddy_viscosity", H5T_NATIVE_DOUBLE, 1, 's', "m^2/s", "eddy viscosity on each slab's top face"},
      {"fluid/free_stream_velocity", H5T_NATIVE_DOUBLE, 0, 'f', "m/s", "free-stream velocity U_inf"},
  };
  return sets;
}

bool is_fluid_set(const Growing& g) { return std::string(g.name).rfind("fluid/", 0) == 0; }

std::string partial_of(const std::string& path) { return path + ".partial"; }

}  // namespace

struct SnapshotWriter::File {
  h5::Handle file;
  std::vector<h5::Handle> sets;  // growing_sets() order; empty handles for fluid sets of a dry run
  std::size_t bodies = 0, balls = 0, slabs = 0;
  std::string on_disk;           // the file's current name

  std::size_t values(const Growing& g) const {
    const std::size_t n = g.items == 'b' ? bodies : g.items == 'n' ? balls : g.items == 's' ? slabs : 1;
    return n * static_cast<std::size_t>(g.per_item == 0 ? 1 : g.per_item);
  }
};

namespace {

std::vector<hsize_t> frame_dims(const Growing& g, std::size_t bodies, std::size_t balls, std::size_t slabs) {
  if (g.items == 'f') return {};
  const std::size_t n = g.items == 'b' ? bodies : g.items == 'n' ? balls : slabs;
  if (g.per_item == 1) return {n};
  return {n, static_cast<hsize_t>(g.per_item)};
}

// Creates the file with its fixed data and empty growing datasets, then starts single-writer mode.
std::unique_ptr<SnapshotWriter::File> create_file(const std::string& name, const Simulation& sim,
                                                  const SnapshotFileInfo& info) {
  h5::silence_library_errors();
  const World& w = sim.world();
  auto f = std::make_unique<SnapshotWriter::File>();
  f->bodies = w.bodies.size();
  f->balls = w.balls.size();
  f->slabs = sim.fluid() ? sim.fluid()->column().slabs() : 0;
  f->on_disk = name;
  h5::Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot make file properties");
  h5::check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "cannot set HDF5 format");
  f->file = h5::Handle(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), H5Fclose,
                       "cannot create " + name);
  const hid_t root = f->file.get();
  h5::write_string_attribute(root, "format", kFormat);
  h5::write_int_attribute(root, "format_version", kFormatVersion);
  h5::write_string_attribute(root, "sheetflow_version", SHEETFLOW_VERSION);
  h5::write_string_attribute(root, "title", info.title);
  h5::write_string_attribute(root, "case_toml", info.case_toml);
  h5::write_string_attribute(root, "units", "SI: m, s, kg, rad; see each dataset's units attribute");

  h5::Handle box = h5::create_group(root, "box");
  const double lo[3] = {w.box.lo.x, w.box.lo.y, w.box.lo.z}, hi[3] = {w.box.hi.x, w.box.hi.y, w.box.hi.z};
  h5::write_fixed(box.get(), "lo", H5T_NATIVE_DOUBLE, {3}, lo, "m", "lower corner; periodic in x and y");
  h5::write_fixed(box.get(), "hi", H5T_NATIVE_DOUBLE, {3}, hi, "m", "upper corner; periodic in x and y");

  h5::Handle bodies = h5::create_group(root, "bodies");
  const std::size_t nb = f->bodies;
  std::vector<std::int32_t> shape(nb);
  std::vector<double> r1(nb), r2(nb), gamma2(nb), d(nb), mass(nb);
  std::vector<std::uint8_t> fixed(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    const ShapeRecord& s = w.shapes[w.bodies.shape[i]];
    shape[i] = static_cast<std::int32_t>(w.bodies.shape[i]);
    r1[i] = s.r1, r2[i] = s.r2, gamma2[i] = s.gamma2, mass[i] = w.bodies.mass[i];
    d[i] = std::cbrt(6.0 * w.bodies.volume[i] / std::numbers::pi);
    fixed[i] = w.bodies.frozen(i) ? 1 : 0;
  }
  const hsize_t nbh = nb;
  h5::write_fixed(bodies.get(), "shape_index", H5T_NATIVE_INT32, {nbh}, shape.data(), "1", "index of the body's shape record");
  h5::write_fixed(bodies.get(), "r1", H5T_NATIVE_DOUBLE, {nbh}, r1.data(), "m", "radius of the first ball");
  h5::write_fixed(bodies.get(), "r2", H5T_NATIVE_DOUBLE, {nbh}, r2.data(), "m", "radius of the second ball (0: sphere)");
  h5::write_fixed(bodies.get(), "gamma2", H5T_NATIVE_DOUBLE, {nbh}, gamma2.data(), "rad", "shape angle gamma_2 (0: sphere)");
  h5::write_fixed(bodies.get(), "volume_equivalent_diameter", H5T_NATIVE_DOUBLE, {nbh}, d.data(), "m",
                  "diameter of the sphere of the body's volume, d_n");
  h5::write_fixed(bodies.get(), "mass", H5T_NATIVE_DOUBLE, {nbh}, mass.data(), "kg", "mass");
  h5::write_fixed(bodies.get(), "fixed", H5T_NATIVE_UINT8, {nbh}, fixed.data(), "1", "1: fixed (never moves)");

  h5::Handle balls = h5::create_group(root, "balls");
  const std::size_t nn = f->balls;
  std::vector<double> radius(w.balls.radius.begin(), w.balls.radius.end());
  std::vector<std::int32_t> owner(nn), ball_shape(nn);
  std::vector<std::uint8_t> ball_fixed(nn);
  for (std::size_t j = 0; j < nn; ++j) {
    owner[j] = static_cast<std::int32_t>(w.balls.body[j]);
    ball_shape[j] = shape[w.balls.body[j]];
    ball_fixed[j] = fixed[w.balls.body[j]];
  }
  const hsize_t nnh = nn;
  h5::write_fixed(balls.get(), "radius", H5T_NATIVE_DOUBLE, {nnh}, radius.data(), "m", "ball radius");
  h5::write_fixed(balls.get(), "body", H5T_NATIVE_INT32, {nnh}, owner.data(), "1", "index of the ball's body");
  h5::write_fixed(balls.get(), "shape_index", H5T_NATIVE_INT32, {nnh}, ball_shape.data(), "1", "its body's shape_index");
  h5::write_fixed(balls.get(), "fixed", H5T_NATIVE_UINT8, {nnh}, ball_fixed.data(), "1", "1: on a fixed body");

  h5::Handle fluid;
  if (f->slabs > 0) {
    fluid = h5::create_group(root, "fluid");
    const FluidColumn& col = sim.fluid()->column();
    std::vector<double> z(f->slabs), top(f->slabs);
    for (std::size_t k = 0; k < f->slabs; ++k) {
      z[k] = col.slab_centre_m(k);
      top[k] = col.dz() * static_cast<double>(k + 1);
    }
    const hsize_t ns = f->slabs;
    h5::write_fixed(fluid.get(), "z", H5T_NATIVE_DOUBLE, {ns}, z.data(), "m", "height of each slab's centre");
    h5::write_fixed(fluid.get(), "top_face_z", H5T_NATIVE_DOUBLE, {ns}, top.data(), "m", "height of each slab's top face");
  }
  for (const Growing& g : growing_sets()) {
    if (is_fluid_set(g) && f->slabs == 0) {
      f->sets.emplace_back();
      continue;
    }
    f->sets.push_back(h5::create_growing(root, g.name, g.type, frame_dims(g, f->bodies, f->balls, f->slabs), g.units,
                                         g.description));
  }
  h5::check(H5Fstart_swmr_write(root), "cannot start single-writer mode on " + name);
  return f;
}

void flush_file(const SnapshotWriter::File& f) {
  h5::check(H5Fflush(f.file.get(), H5F_SCOPE_GLOBAL), "cannot flush " + f.on_disk);
}

}  // namespace

SnapshotWriter::SnapshotWriter(std::string path, const Simulation& sim, const SnapshotFileInfo& info,
                               double interval_s)
    : path_(std::move(path)), interval_s_(interval_s) {
  if (!(interval_s > 0.0)) throw std::invalid_argument("snapshot interval must be positive");
  std::filesystem::remove(path_);  // a finished file of an earlier run of this case is replaced
  file_ = create_file(partial_of(path_), sim, info);
  next_time_s_ = sim.world().time;
}

SnapshotWriter::SnapshotWriter(std::string path, const Simulation& sim, const SnapshotFileInfo& info,
                               double interval_s, const Resume& resume)
    : path_(std::move(path)), interval_s_(interval_s), next_time_s_(resume.next_time_s) {
  if (!(interval_s > 0.0)) throw std::invalid_argument("snapshot interval must be positive");
  h5::silence_library_errors();
  const std::string old_name = partial_of(path_);
  if (resume.frames > 0 && !reopen_finished_output(path_))
    throw std::runtime_error(old_name + " is missing: the checkpoint needs its first " +
                             std::to_string(resume.frames) + " frames; start the run again with --overwrite, or continue "
                             "without them: sheetflow resume RUN_DIR --restart-snapshots");
  // A file left by a killed writer is opened as a reader: single-writer mode keeps it consistent.
  h5::Handle old;
  if (resume.frames > 0) {
    old = h5::Handle(H5Fopen(old_name.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose,
                     old_name + " cannot be opened as HDF5 (damaged?); start the run again with --overwrite");
  }
  const std::string fresh = old_name + ".resume";
  file_ = create_file(fresh, sim, info);
  if (resume.frames > 0) {
    for (std::size_t s = 0; s < growing_sets().size(); ++s) {
      const Growing& g = growing_sets()[s];
      if (!file_->sets[s]) continue;
      h5::Handle src(H5Dopen2(old.get(), g.name, H5P_DEFAULT), H5Dclose, old_name + ": no dataset " + g.name);
      const std::vector<hsize_t> dims = h5::shape(src.get());
      if (dims.empty() || dims[0] < resume.frames)
        throw std::runtime_error(old_name + ": " + g.name + " has fewer frames than the checkpoint records (" +
                                 std::to_string(resume.frames) + "); start the run again with --overwrite");
      std::vector<unsigned char> buffer(file_->values(g) * H5Tget_size(g.type));
      for (hsize_t k = 0; k < resume.frames; ++k) {
        h5::read_frame(src.get(), g.type, k, buffer.data());
        h5::write_frame(file_->sets[s].get(), g.type, k, buffer.data());
        if (s == 0) times_.push_back(*reinterpret_cast<const double*>(buffer.data()));
      }
    }
    frames_ = resume.frames;
    old.reset();
  }
  flush_file(*file_);
  if (std::rename(fresh.c_str(), old_name.c_str()) != 0)
    throw std::runtime_error("cannot rename " + fresh + " to " + old_name);
  file_->on_disk = old_name;
}

SnapshotWriter::~SnapshotWriter() = default;

void SnapshotWriter::observe(const Simulation& sim) {
  const double t = sim.world().time;
  // A frame is due at every multiple of the interval. Output times are whole steps, a little off the
  // multiples: one within a thousandth of the interval (or half a step) before a multiple counts as on it.
  const double slack = std::max(0.5 * sim.options().dt, 1e-3 * interval_s_);
  if (t + slack < next_time_s_) return;
  write(sim);
  next_time_s_ = (std::floor((t + slack) / interval_s_) + 1.0) * interval_s_;
}

void SnapshotWriter::write(const Simulation& sim) {
  if (!file_) throw std::logic_error("SnapshotWriter used after finish");
  const World& w = sim.world();
  if (w.step == last_step_) return;
  last_step_ = w.step;
  const std::size_t nb = w.bodies.size(), nn = w.balls.size();
  std::vector<double> p(3 * nb), q(4 * nb), v(3 * nb), om(3 * nb), bp(3 * nn), bv(3 * nn);
  for (std::size_t i = 0; i < nb; ++i) {
    const Vec3 x = w.box.wrap(w.bodies.position[i]);
    const Quat& o = w.bodies.orientation[i];
    const Vec3& u = w.bodies.velocity[i];
    const Vec3& a = w.bodies.angular_velocity[i];
    p[3 * i] = x.x, p[3 * i + 1] = x.y, p[3 * i + 2] = x.z;
    q[4 * i] = o.w, q[4 * i + 1] = o.x, q[4 * i + 2] = o.y, q[4 * i + 3] = o.z;
    v[3 * i] = u.x, v[3 * i + 1] = u.y, v[3 * i + 2] = u.z;
    om[3 * i] = a.x, om[3 * i + 1] = a.y, om[3 * i + 2] = a.z;
  }
  for (std::size_t j = 0; j < nn; ++j) {
    const std::uint32_t i = w.balls.body[j];
    const Vec3 r = w.balls.position[j] - w.bodies.position[i];
    const Vec3 x = w.box.wrap(w.balls.position[j]);
    const Vec3 u = w.bodies.velocity[i] + cross(w.bodies.angular_velocity[i], r);
    bp[3 * j] = x.x, bp[3 * j + 1] = x.y, bp[3 * j + 2] = x.z;
    bv[3 * j] = u.x, bv[3 * j + 1] = u.y, bv[3 * j + 2] = u.z;
  }
  const double time = w.time;
  const std::uint64_t step = w.step;
  std::vector<double> u, c, nut;
  double u_inf = 0.0;
  if (const FluidCoupling* fl = sim.fluid()) {
    const FluidColumn& col = fl->column();
    u.assign(col.velocity().begin(), col.velocity().end());
    c.assign(col.concentration().begin(), col.concentration().end());
    const auto faces = col.eddy_viscosity_m2_per_s();  // wall face first
    nut.assign(faces.begin() + 1, faces.end());
    u_inf = fl->free_stream().velocity_m_per_s(time);
  }
  const void* data[] = {&time, &step, p.data(), q.data(), v.data(), om.data(), bp.data(), bv.data(),
                        u.data(), c.data(), nut.data(), &u_inf};
  for (std::size_t s = 0; s < growing_sets().size(); ++s) {
    if (s == growing_sets().size() / 2) kill_point("snapshot-frame");  // crash-safety tests
    if (file_->sets[s]) h5::write_frame(file_->sets[s].get(), growing_sets()[s].type, frames_, data[s]);
  }
  ++frames_;
  times_.push_back(time);
  flush_file(*file_);
}

namespace {
std::string xdmf_of(const std::string& h5_path) {
  return (std::filesystem::path(h5_path).parent_path() / "snapshots.xdmf").string();
}
}  // namespace

void SnapshotWriter::flush() {
  if (!file_) return;
  flush_file(*file_);
  write_snapshot_xdmf(partial_of(path_), xdmf_of(path_), times_, file_->balls);
}

void SnapshotWriter::finish(const Simulation& sim) {
  if (!file_) return;
  // The final state, unless a frame was written within a thousandth of the interval before it.
  const double slack = std::max(0.5 * sim.options().dt, 1e-3 * interval_s_);
  if (times_.empty() || sim.world().time - times_.back() > slack) write(sim);
  const std::size_t balls = file_->balls;
  file_.reset();
  const std::string partial = partial_of(path_);
  if (std::rename(partial.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial + " to " + path_);
  write_snapshot_xdmf(path_, xdmf_of(path_), times_, balls);
}

namespace {

// One description of the frames. ParaView has two XDMF readers that agree on no way of pointing at one frame of
// a [frames, balls, 3] dataset: the legacy "XDMF Reader" takes a HyperSlab DataItem, which the Xdmf3 readers
// (ParaView's default) load as empty; they take the slab in the path (file:/set|start:stride:count:dims).
std::string xdmf_text(const std::string& h5, const std::vector<double>& times, std::size_t n, bool xdmf3) {
  const std::size_t frames = times.size();
  auto fixed = [&](const std::string& set, const char* type, int precision) {
    std::ostringstream o;
    o << "<DataItem Dimensions=\"" << n << "\" NumberType=\"" << type << "\" Precision=\"" << precision
      << "\" Format=\"HDF\">" << h5 << ":/balls/" << set << "</DataItem>";
    return o.str();
  };
  auto frame = [&](const std::string& set, hsize_t k) {
    std::ostringstream o;
    if (xdmf3) {
      o << "<DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5
        << ":/balls/" << set << "|" << k << " 0 0:1 1 1:1 " << n << " 3:" << frames << " " << n << " 3</DataItem>";
      return o.str();
    }
    o << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " 3\" Type=\"HyperSlab\">"
      << "<DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 0 1 1 1 1 " << n << " 3</DataItem>"
      << "<DataItem Dimensions=\"" << frames << " " << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
      << h5 << ":/balls/" << set << "</DataItem></DataItem>";
    return o.str();
  };
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!-- sheetflow " SHEETFLOW_VERSION ": the balls of " << h5
    << " as a time series, for ParaView's " << (xdmf3 ? "default Xdmf3 reader" : "legacy XDMF Reader")
    << " (then Glyph > Sphere scaled by radius_m) -->\n"
    << "<Xdmf Version=\"" << (xdmf3 ? "3.0" : "2.0") << "\">\n<Domain>\n<Grid Name=\"balls\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (hsize_t k = 0; k < frames; ++k) {
    x << "<Grid Name=\"frame " << k << "\" GridType=\"Uniform\">\n<Time Value=\"" << times[k] << "\"/>\n"
      << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
      << "<Geometry GeometryType=\"XYZ\">" << frame("position", k) << "</Geometry>\n"
      << "<Attribute Name=\"velocity_m_per_s\" AttributeType=\"Vector\" Center=\"Node\">" << frame("velocity", k)
      << "</Attribute>\n"
      << "<Attribute Name=\"radius_m\" AttributeType=\"Scalar\" Center=\"Node\">" << fixed("radius", "Float", 8)
      << "</Attribute>\n"
      << "<Attribute Name=\"body\" AttributeType=\"Scalar\" Center=\"Node\">" << fixed("body", "Int", 4)
      << "</Attribute>\n"
      << "<Attribute Name=\"shape_index\" AttributeType=\"Scalar\" Center=\"Node\">" << fixed("shape_index", "Int", 4)
      << "</Attribute>\n"
      << "<Attribute Name=\"fixed\" AttributeType=\"Scalar\" Center=\"Node\">" << fixed("fixed", "UChar", 1)
      << "</Attribute>\n</Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace

void write_snapshot_xdmf(const std::string& h5_path, const std::string& xdmf_path, const std::vector<double>& times,
                         std::size_t balls) {
  // Relative: the folder can be moved or copied.
  const std::string h5 = std::filesystem::path(h5_path).filename().string();
  write_file_atomically(xdmf_path, xdmf_text(h5, times, balls, false));
  write_file_atomically(std::filesystem::path(xdmf_path).replace_extension(".xmf").string(),
                        xdmf_text(h5, times, balls, true));
}

}  // namespace sheetflow
