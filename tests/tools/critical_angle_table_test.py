"""tools/critical_angle_table.py: the statistics of a sweep's finished cases, the rise over the spheres paired by
seed, repeats that never failed left out, and the sweep's wall time from the cases' status files."""
import os
import subprocess
import sys
import tempfile
import unittest

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "critical_angle_table.py")
HEADER = "case,status,r2_over_r1,gamma2_over_pi,seed,critical_angle_deg,repose_angle_deg,slip_angle_deg,failed,corey"
ROWS = ["s1,done,0.5,0,1,24,20,18,1,1", "s2,done,0.5,0,2,26,22,20,1,1", "s3,done,0.5,0,3,28,18,22,1,1",
        "b1,done,0.5,0.625,1,30,28,27,1,0.881", "b2,done,0.5,0.625,2,33,29,28,1,0.881",
        "b3,done,0.5,0.625,3,60,,29,0,0.881",  # never failed: out of the critical angle and of the pairs
        "b4,done,0.5,0.625,4,36,30,30,1,0.881", "b5,running,0.5,0.625,5,,,,,"]


def table(folder):
    out = subprocess.run([sys.executable, TOOL, folder], capture_output=True, text=True, check=True)
    return out.stdout


class CriticalAngleTable(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        d = self.dir.name
        with open(os.path.join(d, "sweep.csv"), "w") as f:
            f.write(HEADER + "\n" + "".join(r + "\n" for r in ROWS))
        for name, state, seconds in [("s1", "done", 100.0), ("b1", "done", 300.0), ("b5", "running", 50.0)]:
            os.makedirs(os.path.join(d, "cases", name))
            with open(os.path.join(d, "cases", name, "status.toml"), "w") as f:
                f.write(f"state = '{state}'\nwall_seconds = {seconds}\n")

    def tearDown(self):
        self.dir.cleanup()

    def test_each_shape_has_the_mean_sd_and_standard_error_of_its_failed_repeats(self):
        text = table(self.dir.name)
        self.assertIn("| 0 (spheres) | 1.000 | 3 / 3 | **26.0 ± 2.0** | 1.15 | 20.0 ± 2.0 | 20.0 ± 2.0 | 26 |", text)
        self.assertIn("| 5π/8 | 0.881 | 3 / 4 | **33.0 ± 3.0** | 1.73 | 29.0 ± 1.0 | 28.5 ± 1.3 | 32.9 |", text)

    def test_the_rise_is_paired_over_the_seeds_that_failed_in_both(self):
        # Seeds 1 and 2: 30 - 24 and 33 - 26; seed 3 never failed in the composite bed, seed 4 has no sphere.
        self.assertIn("- 5π/8: +7.0 ± 2.1; paired +6.5 ± 0.5 over 2 seeds", table(self.dir.name))

    def test_the_wall_time_sums_the_done_cases_only(self):
        self.assertIn("Wall time of the 2 done cases (each case's last attempt): 0.11 h of one worker in all "
                      "(100–300 s per case, mean 200 s)", table(self.dir.name))

    def test_a_folder_without_results_is_named_in_the_error(self):
        with tempfile.TemporaryDirectory() as empty:
            out = subprocess.run([sys.executable, TOOL, empty], capture_output=True, text=True)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn(empty, out.stderr)


if __name__ == "__main__":
    unittest.main()
