"""tools/compare_critical_angle.py: the repeats of a run folder and of a sweep folder (cases/*/repeats), and the
holds of each climb (bracket and refine, the angle of repose left out) that its speed-up counts."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
import compare_critical_angle as cca  # noqa: E402

ROW = "r2_over_r1,gamma2_rad,gamma2_over_pi,seed,critical_angle_deg\n0.5,0,0,{seed},{angle}\n"
HOLDS = "phase,angle_deg,mean_downslope_displacement_m,moved\n"


def write_repeat(folder, name, seed, angle, phases):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name + ".csv"), "w") as f:
        f.write(ROW.format(seed=seed, angle=angle))
    with open(os.path.join(folder, name + ".holds.csv"), "w") as f:
        f.write(HOLDS + "".join(f"{p},0,0,0\n" for p in phases))


class Repeats(unittest.TestCase):
    def test_a_run_folder_and_a_sweep_folder_give_their_angles_and_climbs(self):
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "run")
            write_repeat(os.path.join(run, "repeats"), "s1", 1, 25.5, ["refine"] * 5 + ["repose"] * 3)
            sweep = os.path.join(d, "sweep")
            write_repeat(os.path.join(sweep, "cases", "gamma0pi_seed1", "repeats"), "s1", 1, 24.9,
                         ["bracket"] * 2 + ["refine"] * 1)
            angles, climbs = cca.repeats(run)
            self.assertEqual(angles, {(0.5, 0.0, 1): 25.5})
            self.assertEqual(climbs, {(0.5, 0.0, 1): 5})
            angles, climbs = cca.repeats(sweep)
            self.assertEqual(angles, {(0.5, 0.0, 1): 24.9})
            self.assertEqual(climbs, {(0.5, 0.0, 1): 3})

    def test_a_repeat_without_its_holds_log_has_no_climb(self):
        with tempfile.TemporaryDirectory() as d:
            write_repeat(os.path.join(d, "repeats"), "s2", 2, 30.0, ["refine"])
            os.remove(os.path.join(d, "repeats", "s2.holds.csv"))
            self.assertEqual(cca.repeats(d)[1], {(0.5, 0.0, 2): None})


class Summary(unittest.TestCase):
    def test_the_paired_differences_count_the_seeds_that_agree_within_two_tenths_of_a_degree(self):
        with tempfile.TemporaryDirectory() as d:
            for seed, (a, b) in enumerate([(25.5, 25.6), (28.4, 28.4), (26.0, 27.0)], start=1):
                write_repeat(os.path.join(d, "a", "repeats"), f"s{seed}", seed, a, ["refine"] * 10 + ["repose"] * 4)
                write_repeat(os.path.join(d, "b", "repeats"), f"s{seed}", seed, b, ["bracket"] * 2)
            tool = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "compare_critical_angle.py")
            out = subprocess.run([sys.executable, tool, os.path.join(d, "a"), os.path.join(d, "b")],
                                 capture_output=True, text=True, check=True).stdout
            # differences 0.1, 0, 1.0: mean 0.37, sd 0.55; two within 0.2
            self.assertIn("| 0.5, 0 | 3 | 26.6 ± 1.6 | 3 | 27.0 ± 1.4 | 3 | +0.4 ± 0.6 | 2 |", out)
            self.assertIn("A 30, B 6: B is 5.00x faster", out)


if __name__ == "__main__":
    unittest.main()
