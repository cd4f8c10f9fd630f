// Binary checkpoint of the engine's state.
#include "sheetflow/io/checkpoint.hpp"

#include <zlib.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sheetflow/io/atomic_file.hpp"
#include "sheetflow/io/binary_stream.hpp"

namespace sheetflow {

namespace {
// The file: magic, format, program version, payload length and CRC-32 (zlib), then the payload. A run is
// continued only by the version that wrote it: bit-for-bit continuation needs the same arithmetic.
constexpr char kMagic[] = "sheetflow-checkpoint";
// Format 3: the angular momentum of a body with I1 = I2 (every grain) in the world frame (Bodies). Format 2
// held every body's in its body frame and is still read, a grain's turned into the world frame (the same
// motion; round-off differs).
constexpr std::uint32_t kFormat = 3;
constexpr std::uint32_t kFormatBodyFrameSpins = 2;

std::uint32_t crc_of(const std::string& bytes) {
  return static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}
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
    // The pair list's length is the state's, not the case's; its reference positions decide the next rebuild.
    io.any(sim.list_.a_), io.any(sim.list_.b_), io.any(sim.list_.spring_), io.any(sim.list_.position_at_build_);
    io(sim.list_.rebuilds_);
    io(sim.wall_history_.spring);
    // Rolling history only where the case has rolling resistance (the case fixes the layout).
    if (sim.rolling_) io.any(sim.list_.rolling_), io(sim.wall_history_.rolling);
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
  // What is computed from the restored state and cached must be computed again.
  template <class S>
  static void forget_derived(S& sim) {
    sim.list_.forget_cuts();
    sim.plan_body_split();
    if (sim.fluid_) sim.fluid_->derive_drag_constants();
  }
  // A format-2 state: the angular momenta of its bodies with I1 = I2 from the body frame into the world frame.
  template <class S>
  static void spins_to_world_frame(S& sim) {
    auto& b = sim.world_.bodies;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (!b.frozen(i))
        b.angular_momentum[i] = carried_angular_momentum(b.orientation[i], b.inv_inertia[i], b.angular_momentum[i]);
  }
  // What is computed from the restored state once it has passed `refusal` (it follows the state's indices).
  template <class S>
  static void derive_checked(S& sim) {
    sim.list_.derive_wall_candidates(sim.world_);
    sim.list_.note_ball_shapes(sim.world_);
  }
  // Why the restored state cannot be run, if it cannot: the CRC catches damage, these a checkpoint of
  // another case with the same counts, or a file made to pass the CRC, which the step would otherwise follow
  // out of bounds or into NaN (found by fuzzing: fuzz/checkpoint_fuzzer.cpp).
  template <class S>
  static std::optional<std::string> refusal(const S& sim, const Box& case_box) {
    const auto& w = sim.world_;
    const auto& b = w.bodies;
    const auto& l = sim.list_;
    if (!(w.box.lo == case_box.lo && w.box.hi == case_box.hi)) return "was written for another box (another case?)";
    const std::size_t bodies = b.size(), balls = w.balls.size();
    const std::string indices = "holds indices outside its own bodies and balls (not written by this program?)";
    for (std::size_t i = 0; i < bodies; ++i)
      if (b.shape[i] >= w.shapes.size() || std::uint64_t{b.first_ball[i]} + b.ball_count[i] > balls) return indices;
    for (const std::uint32_t owner : w.balls.body)
      if (owner >= bodies) return indices;
    if (l.b_.size() != l.a_.size() || l.spring_.size() != l.a_.size()) return indices;
    if (sim.rolling_ && l.rolling_.size() != l.a_.size()) return indices;
    for (std::size_t p = 0; p < l.a_.size(); ++p)
      if (l.a_[p] >= l.b_[p] || l.b_[p] >= balls) return indices;
    for (std::size_t i = 0; i < bodies; ++i)
      if (!is_finite(b.position[i]) || !is_finite(b.velocity[i]) || !is_finite(b.angular_momentum[i]))
        return "holds a non-finite state of body " + std::to_string(i);
    return std::nullopt;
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
  write_file_atomically(path, checkpoint_bytes(sim, protocol_state));
}

std::string read_checkpoint(const std::string& path, Simulation& sim) {
  return restore_checkpoint_bytes(read_whole_file(path), path, sim);
}

std::string checkpoint_bytes(const Simulation& sim, const std::string& protocol_state) {
  Writer w;
  CheckpointAccess::simulation(w, const_cast<Simulation&>(sim));  // the writer only reads
  w.out.put(sim.fluid() ? sim.fluid()->free_stream().start_s() : 0.0);
  w.out.put(protocol_state);
  const std::string payload = w.out.bytes();
  BinaryOut head;
  head.put(std::string(kMagic));
  head.put(kFormat);
  head.put(std::string(SHEETFLOW_VERSION));
  head.put(static_cast<std::uint64_t>(payload.size()));
  head.put(crc_of(payload));
  return head.bytes() + payload;
}

std::string restore_checkpoint_bytes(const std::string& all, const std::string& path, Simulation& sim) {
  BinaryIn head(all, path);
  std::string magic, version;
  try {
    head.get(magic);
  } catch (const std::runtime_error&) {
    magic.clear();
  }
  if (magic == "sheetflow-checkpoint-1")
    throw std::runtime_error(path + ": a checkpoint of an earlier sheetflow (format 1); this is sheetflow " +
                             SHEETFLOW_VERSION + " (format " + std::to_string(kFormat) +
                             "). Continue it with the program that wrote it, or start the run again with --overwrite");
  if (magic != kMagic) throw std::runtime_error(path + ": not a sheetflow checkpoint (damaged or another file)");
  const auto format = head.get<std::uint32_t>();
  head.get(version);
  if ((format != kFormat && format != kFormatBodyFrameSpins) || version != SHEETFLOW_VERSION)
    throw std::runtime_error(path + ": written by sheetflow " + version + " (checkpoint format " +
                             std::to_string(format) + "); this is sheetflow " + SHEETFLOW_VERSION + " (format " +
                             std::to_string(kFormat) + "). Continue it with the program that wrote it, or start "
                             "the run again with --overwrite");
  const auto length = head.get<std::uint64_t>();
  const auto crc = head.get<std::uint32_t>();
  const std::size_t at = all.size() - head.remaining();
  if (all.size() - at != length || crc_of(all.substr(at)) != crc)
    throw std::runtime_error(path + ": damaged (its length or checksum does not match what it records); "
                             "remove it to start the run again, or run with --overwrite");
  BinaryIn in(all.substr(at), path);
  Reader r{in, path};
  const Box case_box = sim.world().box;
  CheckpointAccess::simulation(r, sim);
  CheckpointAccess::forget_derived(sim);
  if (const auto why = CheckpointAccess::refusal(sim, case_box))
    throw std::runtime_error(path + ": " + *why + "; remove it or run with --overwrite");
  CheckpointAccess::derive_checked(sim);
  if (format == kFormatBodyFrameSpins) CheckpointAccess::spins_to_world_frame(sim);
  // The pair list comes back as saved (same program, same skin): rebuilds then fall on the same steps.
  const double forcing_start = in.get<double>();
  // FreeStream refuses a NaN start with std::invalid_argument; a reader refuses with std::runtime_error
  // (found by fuzzing).
  if (!std::isfinite(forcing_start))
    throw std::runtime_error(path + ": holds a non-finite forcing start time; remove it or run with --overwrite");
  if (FluidCoupling* fluid = sim.fluid()) fluid->start_forcing_at(forcing_start);
  std::string protocol;
  in.get(protocol);
  if (!in.at_end()) throw std::runtime_error(path + ": has trailing bytes (corrupt?)");
  return protocol;
}

}  // namespace sheetflow
