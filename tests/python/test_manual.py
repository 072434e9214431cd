# The claims of docs/manual.md "Modelling a first system" that a model can
# check: twist directions of actuators and sensors, what a sensor paired
# with an actuator reads, weight.g as a scalar.  Each expected number is
# worked out by hand from the statics of the model in the comment.
# SPDX-License-Identifier: GPL-2.0-or-later
import unittest

from eomtest import eom, np


def turning_body(extra):
    """A body free to turn about z only, held by a unit torsion spring to
    ground: a moment M about +z turns it by M rad."""
    s = eom.System("turn")
    s.add_body(name="b", mass=1, momentsofinertia=[1, 1, 1], location=[0, 0, 0])
    s.add_rigid_point(name="hold", body1="b", body2="ground", location=[0, 0, 0], forces=3,
                      moments=2, axis=[0, 0, 1])
    s.add_flex_point(name="tors", body1="b", body2="ground", location=[0, 0, 0], forces=0,
                     moments=1, axis=[0, 0, 1], stiffness=[0, 1])
    for type_name, fields in extra:
        s.add(type_name, **fields)
    return s


def static(system):
    """Static gains of the body's rotation about z and of the outputs."""
    ex = system.linearise().explicit()
    X = -np.linalg.solve(ex.A, ex.B)
    return (ex.phys @ X)[5], ex.C @ X + ex.D, ex.D


def line(type_name, name, up, **fields):
    """A twist item on the z axis: location2 -> location1 is +z when up."""
    l1, l2 = ([0, 0, 1], [0, 0, 0]) if up else ([0, 0, 0], [0, 0, 1])
    return (type_name, dict(name=name, body1="b", body2="ground", location1=l1, location2=l2,
                            twist=1, **fields))


class Manual(unittest.TestCase):
    def test_twist_directions(self):
        for up, sign in ((True, 1.0), (False, -1.0)):
            rz, y, _ = static(turning_body([line("actuator", "u", up),
                                            line("sensor", "y", True)]))
            # the input turns body1 about location2 -> location1
            self.assertAlmostEqual(rz[0], sign, delta=1e-12)
            # the sensor reads body1's rotation about its location2 -> location1
            self.assertAlmostEqual(y[0, 0], sign, delta=1e-12)

    def test_paired_sensor(self):
        rz, y, D = static(turning_body([line("actuator", "u", True, gain=2.0),
                                        line("sensor", "paired", True, gain=3.0, actuator="u"),
                                        line("sensor", "plain", True, gain=3.0)]))
        self.assertAlmostEqual(rz[0], 2.0, delta=1e-12)  # gain 2 on a unit spring
        self.assertAlmostEqual(y[1, 0], 6.0, delta=1e-12)  # 3 * 2
        self.assertAlmostEqual(y[0, 0], 3.0, delta=1e-12)  # 3 * (2 - 1): motion minus input
        self.assertEqual(D[0, 0], -3.0)

    def test_scalar_g(self):
        def preload(g):
            s = eom.loads('{"items": [{"type": "body", "name": "b", "mass": 2},'
                          ' {"type": "rigid_point", "name": "p", "body1": "b", "body2": "ground",'
                          ' "location": [0, 0, 0], "forces": 3, "moments": 3},'
                          ' {"type": "weight", "body": "b", "g": %s}]}' % g)
            return s.linearise().preloads["p"]
        np.testing.assert_array_equal(preload("9.81"), preload("[0, 0, -9.81]"))
        self.assertAlmostEqual(preload("9.81")[2], 2 * 9.81, delta=1e-12)  # holds the weight up


if __name__ == "__main__":
    unittest.main()
