"""The labels of tools/plot_critical_angle.py's gamma2 axis: reduced fractions of pi; sweep tables with and
without the slip column."""
import csv
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
import plot_critical_angle as pca  # noqa: E402


class Gamma2Labels(unittest.TestCase):
    def test_the_paper_sweep_is_labelled_in_lowest_terms(self):
        self.assertEqual([pca.pi_fraction(k / 8) for k in range(1, 9)],
                         ["π/8", "π/4", "3π/8", "π/2", "5π/8", "3π/4", "7π/8", "π"])

    def test_size_ratios_are_written_as_the_fractions_they_were_set_as(self):
        self.assertEqual([pca.ratio_text(r) for r in (0.5, 2 / 3, 0.666667, 0.75)], ["1/2", "2/3", "2/3", "3/4"])
        self.assertEqual([pca.ratio_text(r) for r in (0.3, 0.61803)], ["0.3", "0.61803"])  # no eighths

    def test_other_shapes_keep_their_own_fraction(self):
        self.assertEqual(pca.pi_fraction(2 / 3), "2π/3")
        self.assertEqual(pca.pi_fraction(1 / 3), "π/3")


class SlipColumn(unittest.TestCase):
    HEADER = "case,status,r2_over_r1,gamma2_rad,gamma2_over_pi,critical_angle_deg,repose_angle_deg,failed,corey"

    def rows(self, header, lines):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "sweep.csv")
            with open(path, "w") as f:
                f.write(header + "\n" + "".join(line + "\n" for line in lines))
            return pca.sweep_rows(path)

    def test_a_sweep_written_before_the_slip_column_reads_as_no_slip_angles(self):
        rows, finished = self.rows(self.HEADER, ["a,done,0.5,0,0,19.5,19.5,1,1", "b,pending,0.5,0,0,,,,"])
        self.assertFalse(finished)
        self.assertEqual(rows.size, 1)
        self.assertEqual(rows["critical_angle_deg"][0], 19.5)
        self.assertTrue(all(x != x for x in rows["slip_angle_deg"]))  # NaN

    def test_slip_angles_are_read_where_present(self):
        rows, finished = self.rows(self.HEADER + ",slip_angle_deg", ["a,done,0.5,0,0,25,20,1,1,16.5"])
        self.assertTrue(finished)
        self.assertEqual(rows["slip_angle_deg"][0], 16.5)


class Figure3Table(unittest.TestCase):
    HEADER = ("case,status,r2_over_r1,gamma2_rad,gamma2_over_pi,critical_angle_deg,repose_angle_deg,failed,corey,"
              "slip_angle_deg")

    def test_each_shape_has_the_statistics_of_its_failed_repeats_and_the_papers_angle(self):
        lines = ["s1,done,0.5,0,0,25,20,1,1,16", "s2,done,0.5,0,0,27,22,1,1,18",
                 "b1,done,0.5,1.9634954084936207,0.625,30,29,1,0.881,27",
                 "b2,done,0.5,1.9634954084936207,0.625,60,,0,0.881,28",  # never failed: not in the critical mean
                 "b3,done,0.5,1.9634954084936207,0.625,34,31,1,0.881,29", "x,pending,0.5,0,0,,,,,"]
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "sweep.csv"), "w") as f:
                f.write(self.HEADER + "\n" + "".join(line + "\n" for line in lines))
            rows, _ = pca.sweep_rows(os.path.join(d, "sweep.csv"))
            path = pca.write_table(d, rows)
            with open(path) as f:
                table = list(csv.DictReader(f))
        self.assertEqual(len(table), 2)
        spheres, beach = table
        self.assertEqual(float(spheres["critical_mean_deg"]), 26.0)
        self.assertAlmostEqual(float(spheres["critical_sd_deg"]), 2 ** 0.5, places=12)
        self.assertEqual(float(spheres["slip_mean_deg"]), 17.0)
        self.assertEqual(float(spheres["paper_deg"]), 26.0)
        self.assertEqual((int(beach["repeats"]), int(beach["failed"])), (3, 2))
        self.assertEqual(float(beach["critical_mean_deg"]), 32.0)
        self.assertEqual(int(beach["repose_n"]), 2)
        self.assertEqual(int(beach["slip_n"]), 3)
        self.assertEqual(float(beach["paper_deg"]), 32.9)


if __name__ == "__main__":
    unittest.main()
