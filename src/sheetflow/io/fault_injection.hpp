// A test hook for crash safety: with SHEETFLOW_KILL_AT="<point>:<n>" in the environment, the process kills
// itself (SIGKILL, as `kill -9` would) the n-th time it reaches `point`. Points: "atomic-write NAME" (half-way
// through writing the whole-file replacement of file NAME, e.g. "atomic-write checkpoint.bin"),
// "snapshot-frame" (half-way through the datasets of a snapshot frame). Without the variable it costs one getenv per process.
#pragma once

namespace sheetflow {

void kill_point(const char* point);

}  // namespace sheetflow
