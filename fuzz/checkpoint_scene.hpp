// The two small scenes the checkpoint fuzzer restores into (a bed under a wave, and the same bed dry), and
// the checkpoint header, so that a fuzzed payload can be wrapped with a matching length and CRC-32 and
// reach the payload reader instead of stopping at the checksum.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <memory>
#include <string>

#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow::fuzz {

// 25 fixed balls and 4 composites in an 8 mm box, with or without a 12-slab fluid column.
inline const CaseSpec& checkpoint_case(bool with_fluid) {
  static const std::string dry =
      "title = \"checkpoint fuzz scene\"\nseed = 3\n"
      "[domain]\nlength_x_m = 0.008\nlength_y_m = 0.008\nheight_m = 0.012\n"
      "[fixed_layer]\nball_diameter_m = 0.0016\n"
      "[[grains]]\ncount = 4\ndiameter_m = 0.0015\nz_min_m = 0.0025\n";
  static const std::string wet = dry +
                                 "[fluid]\nslabs = 12\nslab_thickness_m = 0.001\n"
                                 "[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 0.5\nperiod_s = 2.0\n";
  static const CaseSpec dry_case = read_case_text(dry, "checkpoint_scene_dry.toml");
  static const CaseSpec wet_case = read_case_text(wet, "checkpoint_scene.toml");
  return with_fluid ? wet_case : dry_case;
}

// A fresh Simulation of the scene, as the run command builds it before it restores a checkpoint.
inline std::unique_ptr<Simulation> checkpoint_scene(bool with_fluid) {
  static const World dry_world = build_world(checkpoint_case(false));
  static const World wet_world = build_world(checkpoint_case(true));
  return make_simulation(checkpoint_case(with_fluid), with_fluid ? wet_world : dry_world);
}

// The header io/checkpoint.cpp writes before `payload`: magic, format, version, length, CRC-32.
inline std::string checkpoint_header(const std::string& payload) {
  BinaryOut head;
  head.put(std::string("sheetflow-checkpoint"));
  head.put(std::uint32_t{3});  // kFormat of io/checkpoint.cpp
  head.put(std::string(SHEETFLOW_VERSION));
  head.put(static_cast<std::uint64_t>(payload.size()));
  head.put(static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size()))));
  return head.bytes();
}

// The payload of a whole checkpoint (its bytes after the header).
inline std::string checkpoint_payload(const std::string& checkpoint) {
  return checkpoint.substr(checkpoint_header("").size());
}

}  // namespace sheetflow::fuzz
