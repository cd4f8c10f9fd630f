// Binary checkpoint of the engine's state.
#include "sheetflow/io/checkpoint.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/binary_stream.hpp"

namespace sheetflow {

namespace {
constexpr char kMagic[] = "sheetflow-checkpoint-1";
}

struct CheckpointAccess {
  template <class Stream, class S>
  static void bodies(Stream& io, S& b) {
    io(b.position), io(b.velocity), io(b.orientation), io(b.angular_momentum), io(b.mass), io(b.inv_mass);
    io(b.inv_inertia), io(b.volume), io(b.shape), io(b.first_ball), io(b.ball_count), io(b.force), io(b.torque);
    io(b.angular_velocity), io(b.axis);
  }
  template <class Stream, class S>
  static void balls(Stream& io, S& b) {
    io(b.body), io(b.offset), io(b.radius), io(b.cap_side), io(b.cap_plane), io(b.position);
  }
  template <class Stream, class S>
  static void simulation(Stream& io, S& sim) {
    auto& w = sim.world_;
    io(w.time), io(w.step), io(w.gravity), io(w.box), io(w.walls), io(w.shapes);
    bodies(io, w.bodies);
    balls(io, w.balls);
    // The pair list's length is the state's, not the case's.
    io.any(sim.list_.a_), io.any(sim.list_.b_), io.any(sim.list_.spring_), io.any(sim.list_.position_at_build_);
    io(sim.list_.rebuilds_);
    io(sim.wall_history_.spring);
    std::uint8_t has_fluid = sim.fluid_.has_value();
    io(has_fluid);
    if (has_fluid && sim.fluid_) {
      auto& f = *sim.fluid_;
      io(f.column_.u_), io(f.column_.c_), io(f.column_.u_top_);
      io(f.raw_c_), io(f.dudt_), io(f.previous_u_), io(f.d_n_), io(f.fixed_force_x_), io(f.pressure_gradient_);
    } else if (has_fluid) {
      throw std::runtime_error("the checkpoint has a fluid but the case does not");
    }
  }
  // The saved pair list was built with the skin of the program that wrote it. Rebuilding it with this
  // program's skin keeps every pair in contact and its spring, and the forces do not depend on when the
  // list was built (pairs stay sorted; pairs not touching contribute nothing), so the run continues exactly.
  template <class S>
  static void rebuild_pair_list(S& sim) {
    if (!sim.has_balls()) return;
    const std::uint64_t rebuilds = sim.list_.rebuilds_;
    sim.list_.rebuild(sim.world_);
    sim.list_.rebuilds_ = rebuilds;  // the count is of the run's own rebuilds
  }
};

namespace {

struct Writer {
  BinaryOut out;
  template <class T>
  void operator()(const T& v) { out.put(v); }
  template <class T>
  void any(const T& v) { out.put(v); }
};

// Reads into the live state, checking that every vector keeps the length the case gave it.
struct Reader {
  BinaryIn& in;
  std::string file;
  template <class T>
  void operator()(T& v) { in.get(v); }
  template <class T>
  void any(std::vector<T>& v) { in.get(v); }
  template <class T>
  void operator()(std::vector<T>& v) {
    const std::size_t expected = v.size();
    in.get(v);
    if (v.size() != expected) {
      std::ostringstream m;
      m << file << ": holds " << v.size() << " entries where the case has " << expected
        << " (a checkpoint of another case?); remove it or run with --overwrite";
      throw std::runtime_error(m.str());
    }
  }
};

}  // namespace

void write_checkpoint(const std::string& path, const Simulation& sim, const std::string& protocol_state) {
  Writer w;
  w.out.put(std::string(kMagic));
  CheckpointAccess::simulation(w, const_cast<Simulation&>(sim));  // the writer only reads
  w.out.put(sim.fluid() ? sim.fluid()->free_stream().start_s() : 0.0);
  w.out.put(protocol_state);
  write_file_atomically(path, w.out.bytes());
}

std::string read_checkpoint(const std::string& path, Simulation& sim) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open the checkpoint");
  std::ostringstream bytes;
  bytes << f.rdbuf();
  BinaryIn in(bytes.str(), path);
  std::string magic;
  in.get(magic);
  if (magic != kMagic) throw std::runtime_error(path + ": not a sheetflow checkpoint of this version (" + kMagic + ")");
  Reader r{in, path};
  CheckpointAccess::simulation(r, sim);
  CheckpointAccess::rebuild_pair_list(sim);
  const double forcing_start = in.get<double>();
  if (FluidCoupling* fluid = sim.fluid()) fluid->start_forcing_at(forcing_start);
  std::string protocol;
  in.get(protocol);
  if (!in.at_end()) throw std::runtime_error(path + ": has trailing bytes (corrupt?)");
  return protocol;
}

}  // namespace sheetflow
