"""The labels of tools/plot_critical_angle.py's gamma2 axis: reduced fractions of pi."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
import plot_critical_angle as pca  # noqa: E402


class Gamma2Labels(unittest.TestCase):
    def test_the_paper_sweep_is_labelled_in_lowest_terms(self):
        self.assertEqual([pca.pi_fraction(k / 8) for k in range(1, 9)],
                         ["π/8", "π/4", "3π/8", "π/2", "5π/8", "3π/4", "7π/8", "π"])

    def test_other_shapes_keep_their_own_fraction(self):
        self.assertEqual(pca.pi_fraction(2 / 3), "2π/3")
        self.assertEqual(pca.pi_fraction(1 / 3), "π/3")


if __name__ == "__main__":
    unittest.main()
