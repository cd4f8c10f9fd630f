// Opens a run's particle snapshots (snapshots.xdmf over snapshots.h5) in ParaView, headless, with
// tools/render_snapshot.py under `xvfb-run -a pvbatch`, and checks that every ball was loaded and drawn.
// pvbatch (package paraview) and xvfb-run (package xvfb) are installed by scripts/setup.sh; without them the
// test fails and says so.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <sstream>
#include <string>

#include "../app/sheetflow_binary.hpp"

namespace sheetflow {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::RunResult;
using testing::sheetflow_in;
using testing::TempFolder;
using testing::write_text;

RunResult shell(const fs::path& dir, const std::string& command) { return testing::shell_in(dir, command); }

bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// 10 spheres and 10 beach-sand composites (two balls each) dropping onto a rough base of fixed balls in a
// 6 x 6 mm periodic box, with a snapshot every 5 ms.
std::string tiny_case() {
  return "title = \"ParaView test drop\"\nseed = 5\n"
         "[domain]\nlength_x_m = 0.006\nlength_y_m = 0.006\nheight_m = 0.01\n"
         "[material]\nnormal_stiffness_N_per_m = 8000.0\nrestitution = 0.6\n"
         "[fixed_layer]\nball_diameter_m = 0.001\n"
         "[[grains]]\ncount = 10\nshape = \"sphere\"\ndiameter_m = 0.001\nz_min_m = 0.0012\nz_max_m = 0.005\n"
         "[[grains]]\ncount = 10\nshape = \"composite\"\ndiameter_m = 0.001\nplacement = \"random\"\n"
         "z_min_m = 0.0055\n"
         "[time]\nduration_s = 0.02\n"
         "[output]\ninterval_s = 0.005\nsnapshot_interval_s = 0.005\n";
}

// The integer after `key ` at the start of a line of `text`, or -1. (No <regex>: GCC 12 warns inside it
// under the sanitizer build's -Werror.)
long number_after(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + " ", 0) == 0) {
      try {
        return std::stol(line.substr(key.size() + 1));
      } catch (const std::exception&) {
        return -1;
      }
    }
  return -1;
}

// From the line "time: T s (frame K of F)": T, K and F; false if there is none.
bool frame_line(const std::string& text, double& t, long& k, long& f) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("time: ", 0) == 0 && std::sscanf(line.c_str(), "time: %lf s (frame %ld of %ld)", &t, &k, &f) == 3)
      return true;
  return false;
}

TEST(ParaView, OpensTheSnapshotsOfARunAndRendersEveryBall) {
  ASSERT_TRUE(on_path("pvbatch")) << "pvbatch (ParaView) is not installed: run scripts/setup.sh as root";
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run (package xvfb) is not installed: run scripts/setup.sh as root";

  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_case());
  const RunResult run = sheetflow_in(tmp.path(), "run -q case.toml -o out");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const fs::path out = tmp.path() / "out";
  ASSERT_TRUE(fs::is_regular_file(out / "snapshots.xdmf"));
  ASSERT_TRUE(fs::is_regular_file(out / "snapshots.h5"));

  // The number of balls, read from the file independently of the script.
  const RunResult count = shell(tmp.path(), "/usr/bin/python3 -c 'import h5py, sys; "
                                            "print(h5py.File(sys.argv[1], \"r\")[\"balls/radius\"].shape[0])' "
                                            "out/snapshots.h5");
  ASSERT_EQ(count.exit_code, 0) << count.err;
  const long balls = std::stol(count.out);
  EXPECT_GT(balls, 30) << "10 spheres, 10 composites of two balls, and the fixed base";

  const std::string script = std::string(SHEETFLOW_SOURCE_DIR) + "/tools/render_snapshot.py";
  const RunResult pv = shell(tmp.path(), "xvfb-run -a pvbatch '" + script + "' out --size 640 360 --out out/side.png");
  ASSERT_EQ(pv.exit_code, 0) << "stdout:\n" << pv.out << "\nstderr:\n" << pv.err;
  EXPECT_EQ(number_after(pv.out, "points:"), balls) << "every ball is a point of the frame read\n" << pv.out;
  EXPECT_EQ(number_after(pv.out, "balls:"), balls) << pv.out;
  double frame_time = 0.0;
  long frame = -1, frames = -1;
  ASSERT_TRUE(frame_line(pv.out, frame_time, frame, frames)) << pv.out;
  EXPECT_GE(frames, 5) << "a frame every 5 ms over 0.02 s, the first at t = 0\n" << pv.out;
  EXPECT_EQ(frame, frames - 1) << "the last frame by default\n" << pv.out;
  EXPECT_NEAR(frame_time, 0.02, 1e-4) << "the end of the run\n" << pv.out;
  EXPECT_NE(pv.out.find("wrote: " + (out / "side.png").string()), std::string::npos) << pv.out;

  // A PNG of the requested size: the signature, then the IHDR chunk with width and height (big-endian).
  const fs::path png = out / "side.png";
  ASSERT_TRUE(fs::is_regular_file(png)) << pv.out;
  const std::string bytes = read_text(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), 640u);
  EXPECT_EQ(be32(20), 360u);

  // Not blank: decoded, it has many colours, a good share of pixels that are not the white background, and
  // some coloured (not grey) ones: the mobile balls on the colour map, beside the grey fixed base.
  const RunResult px = shell(tmp.path(),
                             "/usr/bin/python3 -c 'import sys, numpy as np, matplotlib.image as m; "
                             "a = m.imread(sys.argv[1])[..., :3]; "
                             "q = np.round(a * 255).astype(int); "
                             "colours = len(np.unique(q[..., 0] * 65536 + q[..., 1] * 256 + q[..., 2])); "
                             "ink = float((a.min(axis=2) < 0.9).mean()); "
                             "hue = float(((a.max(axis=2) - a.min(axis=2)) > 0.15).mean()); "
                             "print(colours, ink, hue)' out/side.png");
  ASSERT_EQ(px.exit_code, 0) << px.err;
  std::istringstream in(px.out);
  long colours = 0;
  double ink = 0.0, hue = 0.0;
  in >> colours >> ink >> hue;
  EXPECT_GT(colours, 200) << "distinct colours (shaded spheres, colour bar): " << px.out;
  EXPECT_GT(ink, 0.10) << "fraction of pixels that are not background: " << px.out;
  EXPECT_GT(hue, 0.02) << "fraction of coloured pixels: " << px.out;
}

TEST(ParaView, OpensTheXdmf3DescriptionWithItsDefaultReaderFrameByFrame) {
  ASSERT_TRUE(on_path("pvbatch")) << "pvbatch (ParaView) is not installed: run scripts/setup.sh as root";
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run (package xvfb) is not installed: run scripts/setup.sh as root";
  TempFolder tmp;
  write_text(tmp.path() / "case.toml", tiny_case());
  ASSERT_EQ(sheetflow_in(tmp.path(), "run -q case.toml -o out").exit_code, 0);
  ASSERT_TRUE(fs::is_regular_file(tmp.path() / "out" / "snapshots.xmf"));
  // The reader ParaView picks itself (a double click in the GUI), the first and last frames.
  write_text(tmp.path() / "open.py",
             "from paraview.simple import *\n"
             "r = OpenDataFile('out/snapshots.xmf')\n"
             "r.UpdatePipelineInformation()\n"
             "t = r.TimestepValues\n"
             "for k in (0, len(t) - 1):\n"
             "    r.UpdatePipeline(t[k])\n"
             "    d = servermanager.Fetch(r)\n"
             "    a = d.GetPointData().GetArray('velocity_m_per_s')\n"
             "    print('reader', r.GetXMLName(), 'frames', len(t), 'frame', k, 'points', d.GetNumberOfPoints(),\n"
             "          'radius', d.GetPointData().GetArray('radius_m') is not None,\n"
             "          'speed', max(abs(a.GetRange(c)[i]) for c in range(3) for i in range(2)))\n");
  const RunResult pv = shell(tmp.path(), "xvfb-run -a pvbatch open.py");
  ASSERT_EQ(pv.exit_code, 0) << pv.out << pv.err;
  const RunResult count = shell(tmp.path(), "/usr/bin/python3 -c 'import h5py; f = h5py.File(\"out/snapshots.h5\", \"r\"); "
                                            "print(f[\"balls/radius\"].shape[0], f[\"time\"].shape[0])'");
  std::istringstream in(count.out);
  long balls = 0, frames = 0;
  in >> balls >> frames;
  ASSERT_GT(balls, 30);
  for (const char* k : {"frame 0 ", "frame "}) {
    const std::string frame = std::string(k) == "frame " ? "frame " + std::to_string(frames - 1) + " " : k;
    const std::string line = "reader Xdmf3ReaderS frames " + std::to_string(frames) + " " + frame + "points " +
                             std::to_string(balls) + " radius True";
    EXPECT_NE(pv.out.find(line), std::string::npos) << "expected: " << line << "\n" << pv.out;
  }
  // At t = 0 nothing moves; at the end the dropped grains do.
  EXPECT_NE(pv.out.find("frame 0 points " + std::to_string(balls) + " radius True speed 0.0"), std::string::npos) << pv.out;
  EXPECT_EQ(pv.out.find("frame " + std::to_string(frames - 1) + " points " + std::to_string(balls) + " radius True speed 0.0\n"),
            std::string::npos) << pv.out;
}

}  // namespace
}  // namespace sheetflow
