"""tools/critical_angle_sensitivity.py: each setting against the reference sweep's case of the same shape and
seed, unfinished cases left out, the paired difference with its standard error."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
import critical_angle_sensitivity as cas  # noqa: E402

HEADER = "case,status,setting,seed,r2_over_r1,gamma2_over_pi,critical_angle_deg\n"


def write_sweep(folder, rows):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "sweep.csv"), "w") as f:
        f.write(HEADER + "".join(",".join(str(v) for v in r) + "\n" for r in rows))
    return folder


def sweeps(d, reference_rows, sensitivity_rows):
    """A reference and a sensitivity sweep folder in d."""
    return (write_sweep(os.path.join(d, "ref"), reference_rows), write_sweep(os.path.join(d, "sens"), sensitivity_rows))


def table(reference, sensitivity):
    """The tool's printed table for two sweep folders."""
    tool = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "critical_angle_sensitivity.py")
    return subprocess.run([sys.executable, tool, reference, sensitivity], capture_output=True, text=True,
                          check=True).stdout


class Sensitivities(unittest.TestCase):
    def test_each_setting_is_paired_with_the_reference_of_its_shape_and_seed(self):
        with tempfile.TemporaryDirectory() as d:
            ref = write_sweep(os.path.join(d, "ref"), [
                ("g0_s1", "done", "", 1, 0.5, 0, 26.0), ("g0_s2", "done", "", 2, 0.5, 0, 27.0),
                ("g5_s1", "done", "", 1, 0.5, 0.625, 31.0), ("g5_s2", "done", "", 2, 0.5, 0.625, 33.0)])
            sens = write_sweep(os.path.join(d, "sens"), [
                ("hold2_s1", "done", "hold2", 1, 0.5, 0.625, 32.0), ("roll_s1", "done", "roll", 1, 0.5, 0, 29.0),
                ("hold2_s2", "done", "hold2", 2, 0.5, 0.625, 35.0), ("roll_s2", "pending", "roll", 2, 0.5, 0, ""),
                ("hold2_s3", "done", "hold2", 3, 0.5, 0.625, 40.0)])   # seed 3 has no reference
            got = cas.sensitivities(cas.finished(ref), cas.finished(sens))
            self.assertEqual(got, [("hold2", (0.5, 0.625), [(32.0, 31.0), (35.0, 33.0)]),
                                   ("roll", (0.5, 0.0), [(29.0, 26.0)])])
            out = table(ref, sens)
            # differences 1 and 2: mean 1.5, sd 0.71, SE 0.5, t 3
            self.assertIn("| hold2 | 0.5, 0.625 | 2 | 33.5 ± 2.1 | 32.0 ± 1.4 | +1.5 | 0.5 | +3.0 |", out)
            self.assertIn("| roll | 0.5, 0 | 1 | 29.0 | 26.0 | +3.0 | – | – |", out)

    def test_a_setting_that_changed_no_seed_says_so(self):
        with tempfile.TemporaryDirectory() as d:
            ref, sens = sweeps(d, [("g_s1", "done", "", 1, 0.5, 0.625, 28.4),
                                   ("g_s2", "done", "", 2, 0.5, 0.625, 30.7)],
                               [("caps_s1", "done", "caps", 1, 0.5, 0.625, 28.4),
                                ("caps_s2", "done", "caps", 2, 0.5, 0.625, 30.7)])
            self.assertEqual(cas.paired([(28.4, 28.4), (30.7, 30.7)]), (0.0, 0.0, None))
            out = table(ref, sens)
            row = "| caps | 0.5, 0.625 | 2 | 29.5 ± 1.6 | 29.5 ± 1.6 | 0, every seed equal | 0.0 | – |"
            self.assertIn(row, out)

    def test_a_setting_on_two_shapes_gives_a_row_per_shape(self):
        with tempfile.TemporaryDirectory() as d:
            ref, sens = sweeps(d, [("g0_s1", "done", "", 1, 0.5, 0, 26.0), ("g8_s1", "done", "", 1, 0.5, 1, 35.0)],
                               [("a", "done", "deep", 1, 0.5, 0, 27.0), ("b", "done", "deep", 1, 0.5, 1, 36.5)])
            got = cas.sensitivities(cas.finished(ref), cas.finished(sens))
            self.assertEqual(got, [("deep", (0.5, 0.0), [(27.0, 26.0)]), ("deep", (0.5, 1.0), [(36.5, 35.0)])])

    def test_a_missing_setting_column_is_named(self):
        with tempfile.TemporaryDirectory() as d:
            ref = write_sweep(os.path.join(d, "ref"), [("g0_s1", "done", "", 1, 0.5, 0, 26.0)])
            with self.assertRaises(SystemExit) as e:
                cas.sensitivities(cas.finished(ref), cas.finished(ref), "mu")
            self.assertIn("no column 'mu'", str(e.exception.code))


if __name__ == "__main__":
    unittest.main()
