"""Self-checks of reference/remus6dof_reference.py (SPEC §17), standard library only.

Run from the repository root or from reference/:
    python3 -m unittest discover -s reference -p 'test_*.py' -v

Every check asserts a fact SPEC §17 states or one worked out by hand (in the comments).
"""

import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import remus6dof_reference as r6  # noqa: E402
import remus_reference as rr  # noqa: E402  (§10, for the vertical-plane reduction)


class MassMatrix(unittest.TestCase):
    def test_symmetric_positive_definite_and_inverted(self):
        m = r6.mass_matrix(r6.C)
        for i in range(6):
            for j in range(6):
                self.assertEqual(m[i][j], m[j][i])
        # Cholesky succeeds exactly for a symmetric positive definite matrix.
        low = [[0.0] * 6 for _ in range(6)]
        for i in range(6):
            for j in range(i + 1):
                s = sum(low[i][k] * low[j][k] for k in range(j))
                if i == j:
                    self.assertGreater(m[i][i] - s, 0.0)
                    low[i][i] = math.sqrt(m[i][i] - s)
                else:
                    low[i][j] = (m[i][j] - s) / low[j][j]
        inv = r6.invert(m)
        for i in range(6):
            for j in range(6):
                p = sum(m[i][k] * inv[k][j] for k in range(6))
                self.assertAlmostEqual(p, 1.0 if i == j else 0.0, delta=1e-14)


class Constants(unittest.TestCase):
    def test_k_q_and_the_adjusted_values(self):
        n1500 = 1500.0 * r6.RPM
        self.assertAlmostEqual(r6.C["KQ"] * n1500 ** 2, -0.543, delta=1e-15)
        self.assertAlmostEqual(r6.C["KQ"], -2.200696e-5, delta=5e-12)
        self.assertEqual(r6.C["Yvv"], 10.0 * r6.C["Zww"])
        self.assertEqual(r6.C["Nrr"], r6.C["Mqq"] / 2.0)


class Facts(unittest.TestCase):
    def test_level_trim_at_1_5(self):
        # SPEC §17: δ_r ≈ −1.21° against the propeller torque, φ = −5.72°.
        t = r6.trim(r6.Plant(r6.C, r6.DEFAULT_ACTUATORS), 1.5)
        self.assertAlmostEqual(math.degrees(t["delta_r"]), -1.21, delta=0.005)
        self.assertAlmostEqual(math.degrees(t["phi"]), -5.72, delta=0.005)

    def test_without_propeller_torque_the_trim_is_section_10s(self):
        c = dict(r6.C)
        c["KQ"] = 0.0
        t = r6.trim(r6.Plant(c, r6.DEFAULT_ACTUATORS), 1.5)
        for key, spec in (("theta", rr.SPEC_TRIM_1P5["theta"]), ("w", rr.SPEC_TRIM_1P5["w"]),
                          ("n", rr.SPEC_TRIM_1P5["n"]), ("delta_s", rr.SPEC_TRIM_1P5["delta"])):
            self.assertAlmostEqual(t[key], spec, delta=1e-8 * max(1.0, abs(spec)))
        self.assertAlmostEqual(t["phi"], 0.0, delta=1e-12)

    def test_positive_rudder_turns_the_nose_to_port(self):
        p = r6.Plant(r6.C, r6.DEFAULT_ACTUATORS)
        y = [0.0] * 15
        y[6] = 1.5  # u
        d = p.derivative(y, (0.0, 0.0, 0.0))
        y[14] = 0.1  # δ_r
        e = p.derivative(y, (0.0, 0.0, 0.1))
        self.assertGreater(e[7], d[7])   # +Y: v̇ grows
        self.assertLess(e[11], d[11])    # −N: ṙ falls, the nose goes to port

    def test_vertical_plane_reduces_to_section_10(self):
        # v = p = r = φ = ψ = 0, K_Q = 0: (u̇, ẇ, q̇) as remus_reference.py's §10 model.
        c = dict(r6.C)
        c["KQ"] = 0.0
        p = r6.Plant(c, r6.DEFAULT_ACTUATORS)
        theta, u, w, q, n, ds = 0.1, 1.4, -0.1, 0.03, 150.0, -0.15
        y = [0.0, 0.0, 10.0, 0.0, theta, 0.0, u, 0.0, w, 0.0, q, 0.0, n, ds, 0.0]
        d = p.derivative(y, (n, ds, 0.0))
        want = rr.accelerations(theta, u, w, q, n, ds)
        for got, exp in zip((d[6], d[8], d[10]), want):
            self.assertAlmostEqual(got, exp, delta=1e-13)
        for i in (1, 3, 5, 7, 9, 11):
            self.assertEqual(d[i], 0.0)


if __name__ == "__main__":
    unittest.main()
