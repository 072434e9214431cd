# The smd built with System.add_* equals the smd loaded from smd.json, bit
# for bit; the generated add_<type> methods cover every item type.
# SPDX-License-Identifier: GPL-2.0-or-later
import inspect
import math
import unittest

from eomtest import eom, np, data, same_array_bits


def build_smd(m=1.0, k=10.0, c=0.1):
    s = eom.System("Spring Mass Damper")
    s.add_body(name="block", mass=m, location=[0, 0, 1])
    s.add_rigid_point(name="slider", body1="block", body2="ground", location=(0, 0, 1),
                      forces=2, moments=3, axis=np.array([0.0, 0.0, 1.0]))
    s.add_flex_point(name="spring", body1="block", body2="ground", location=[0, 0, 0.5],
                     forces=1, moments=0, axis=[0, 0, 1], stiffness=[k, 0], damping=[c, 0])
    s.add_actuator(name="f", body1="block", body2="ground", location1=[0, 0, 1],
                   location2=[0, 0, 0], units="N")
    s.add_sensor(name="z", body1="block", body2="ground", location1=[0, 0, 1],
                 location2=[0, 0, 0], units="m")
    s.add_sensor(name="z dot", body1="block", body2="ground", location1=[0, 0, 1],
                 location2=[0, 0, 0], order=2, units="m/s")
    s.add("sensor", name="spring force", body1="block", body2="ground", location1=[0, 0, 1],
          location2=[0, 0, 0], gain=k, units="N")
    return s


def same_value(a, b):
    if isinstance(a, np.ndarray):
        return same_array_bits(a, b)
    if isinstance(a, float):
        return isinstance(b, float) and (a == b or math.isnan(a) and math.isnan(b))
    return a == b


class BuildEqualsLoad(unittest.TestCase):
    def test_items(self):
        built, loaded = build_smd(), eom.load(data("smd.json"))
        self.assertEqual(built.name, loaded.name)
        self.assertEqual(len(built), len(loaded))
        for i in range(len(built)):
            (tb, fb), (tl, fl) = built.item(i), loaded.item(i)
            self.assertEqual(tb, tl)
            self.assertEqual(list(fb), list(fl))
            for key in fb:
                self.assertTrue(same_value(fb[key], fl[key]), "item %d %s: %r != %r"
                                % (i, key, fb[key], fl[key]))

    def test_linearisation(self):
        for params in ({}, {"k": 7.25, "c": 0.5, "m": 2.0}):
            a = build_smd(**params).linearise()
            b = eom.load(data("smd.json"), **params).linearise()
            for key in ("A", "B", "C", "D", "E", "phys"):
                self.assertTrue(same_array_bits(getattr(a, key), getattr(b, key)), key)
            for key in ("input_names", "output_names", "input_units", "output_units",
                        "body_names", "warnings", "dimensions"):
                self.assertEqual(getattr(a, key), getattr(b, key), key)
            for d in ("preloads", "deflections"):
                self.assertEqual(list(getattr(a, d)), list(getattr(b, d)))
                for k in getattr(a, d):
                    self.assertTrue(same_array_bits(getattr(a, d)[k], getattr(b, d)[k]))
            ea, eb = a.analyse().eigenvalues, b.analyse().eigenvalues
            self.assertTrue(same_array_bits(ea, eb))


class Generated(unittest.TestCase):
    def test_every_type(self):
        names = eom.item_types()
        self.assertIn("body", names)
        self.assertIn("triangle_5", names)
        for t in names:
            method = getattr(eom.System, "add_" + t)
            params = list(inspect.signature(method).parameters)[1:]
            self.assertEqual(params, [f.name for f in eom.item_fields(t)])
            self.assertEqual(params[:2], ["name", "group"])
            self.assertIn(t, method.__doc__)

    def test_defaults(self):
        # The defaults are the library's (eom_item_init_size), as the table says.
        s = eom.System()
        s.add_triangle_3(body1="a", body2="b", body3="c")
        fields = s.item(0)[1]
        self.assertEqual(fields["thickness"], 1.0)
        self.assertEqual(fields["psn_ratio"], 0.5)
        self.assertTrue(np.all(np.isnan(fields["location1"])))
        s.add_sensor(body1="a", body2="b")
        self.assertEqual(s.item(1)[1]["order"], 1)

    def test_weight_scalar_g(self):
        s = eom.System()
        s.add_body(name="b", mass=2)
        s.add_weight(body="b", g=9.81)
        s.add_weight(body="b", g=[1, 2, 3])
        self.assertTrue(same_array_bits(s.item(1)[1]["g"], np.array([0.0, 0.0, -9.81])))
        self.assertTrue(same_array_bits(s.item(2)[1]["g"], np.array([1.0, 2.0, 3.0])))

    def test_strings_are_copied(self):
        s = eom.System()
        name = "".join(["bl", "öck"])  # a fresh non-ASCII string
        s.add_body(name=name, mass=1.0)
        del name
        for _ in range(100):
            bytearray(b"x" * 64)  # churn the allocator
        self.assertEqual(s.item(0)[1]["name"], "blöck")
        s.name = "Système"
        self.assertEqual(s.name, "Système")

    def test_integers_and_vectors(self):
        s = eom.System()
        s.add_spring(body1="a", body2="b", twist=np.int32(1), stiffness=np.float32(2.5))
        s.add_spring(body1="a", body2="b", twist=1.0)
        self.assertEqual(s.item(0)[1]["twist"], 1)
        self.assertEqual(s.item(0)[1]["stiffness"], 2.5)
        with self.assertRaises(ValueError):
            s.add_spring(twist=1.5)
        with self.assertRaisesRegex(ValueError, "location1.*3 numbers"):
            s.add_spring(location1=[1, 2])
        with self.assertRaisesRegex(TypeError, "stiffness.*number"):
            s.add_spring(stiffness="k")
        with self.assertRaisesRegex(TypeError, "body1.*string"):
            s.add_spring(body1=3)
        self.assertEqual(len(s), 2)  # the refused ones were not added


if __name__ == "__main__":
    unittest.main()
