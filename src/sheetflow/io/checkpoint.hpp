// Checkpoints: the whole state of a Simulation (bodies, balls, contact springs and neighbour list, fluid
// column and its coupling) and a protocol's own state, in one binary file written atomically. A run
// restored from it continues bit for bit as if it had not stopped.
#pragma once

#include <string>

#include "sheetflow/engine/simulation.hpp"

namespace sheetflow {

// Writes `path` (temporary file, fsync, rename). `protocol_state` is an opaque blob of the protocol.
void write_checkpoint(const std::string& path, const Simulation& sim, const std::string& protocol_state);

// Restores `sim`, which must have been built from the same case (same bodies, balls, walls and fluid
// slabs; checked), and returns the protocol blob. Throws std::runtime_error naming the file and what does
// not match.
std::string read_checkpoint(const std::string& path, Simulation& sim);

// The same as bytes in memory (a protocol that keeps a second Simulation stores it inside its blob).
// `what` names the bytes in error messages.
std::string checkpoint_bytes(const Simulation& sim, const std::string& protocol_state);
std::string restore_checkpoint_bytes(const std::string& bytes, const std::string& what, Simulation& sim);

}  // namespace sheetflow
