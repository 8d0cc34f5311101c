"""cmasim.load_world, cmasim.World and cmasim.WorldError."""

import os
import unittest
import warnings

import cmasim
from helpers import EXTERNAL, SOURCE_DIR, scratch_dir, small_world


class LoadWorld(unittest.TestCase):
    def test_a_file_text_and_the_default(self):
        w = cmasim.load_world(os.path.join(SOURCE_DIR, "worlds", "crossing.yaml"))
        self.assertTrue(w.file.endswith("crossing.yaml"))
        self.assertGreater(w.drone_count, 0)
        t = cmasim.load_world(small_world())
        self.assertEqual(t.name, "small")
        self.assertEqual((t.drone_count, t.obstacle_count), (3, 7))
        self.assertEqual(t.arena_size, (8.0, 6.0, 4.0))
        self.assertEqual(t.physics_rate, 240.0)
        d = cmasim.load_world()
        self.assertEqual(d.file, "<embedded>/default.yaml")
        import pathlib
        p = cmasim.load_world(pathlib.Path(SOURCE_DIR) / "worlds" / "hover.yaml")
        self.assertTrue(p.file.endswith("hover.yaml"))

    def test_seed_and_duration_override_and_reload(self):
        a = cmasim.load_world(small_world(), seed=5, duration=1.5)
        self.assertEqual((a.seed, a.duration), (5, 1.5))
        b = a.reload(seed=6)
        self.assertEqual((b.seed, b.duration), (6, 1.5))
        self.assertEqual(a.seed, 5)  # immutable

    def test_community_info(self):
        w = cmasim.load_world(small_world(EXTERNAL))
        (c,) = w.communities
        self.assertEqual(c["name"], "alpha")
        self.assertEqual(c["planner"], "external")
        self.assertTrue(c["external"])
        self.assertEqual((c["rate"], c["vmax"], c["count"]), (48.0, 1.0, 3))
        self.assertIn("small", repr(w))


class WorldErrors(unittest.TestCase):
    def test_bad_text_raises_with_file_line_col(self):
        text = small_world().replace("duration: 3", "duration: -3")
        with self.assertRaises(cmasim.WorldError) as cm:
            cmasim.load_world(text)
        self.assertIsInstance(cm.exception, ValueError)
        self.assertRegex(str(cm.exception), r"^<string>:3:11: error: ")
        self.assertEqual(len(cm.exception.diagnostics), 1)

    def test_every_problem_at_once(self):
        text = small_world().replace("duration: 3", "duration: -3").replace(
            "count: 3", "count: x")
        with self.assertRaises(cmasim.WorldError) as cm:
            cmasim.load_world(text)
        self.assertGreaterEqual(len(cm.exception.diagnostics), 2)
        self.assertEqual(str(cm.exception).count(": error: "), len(cm.exception.diagnostics))

    def test_same_text_as_the_command_line(self):
        # A file in tests/data/bad: its first line says what the command line reports.
        path = os.path.join(SOURCE_DIR, "tests", "data", "bad", "planner_unknown_type.yaml")
        with open(path, encoding="utf-8") as f:
            expect = f.readline().split("# expect: ", 1)[1].strip()
        with self.assertRaises(cmasim.WorldError) as cm:
            cmasim.load_world(path)
        self.assertIn(path + ":" + expect.split(":")[0], str(cm.exception))
        self.assertIn(expect.split(": ", 1)[1], str(cm.exception))

    def test_missing_file(self):
        with self.assertRaises(cmasim.WorldError) as cm:
            cmasim.load_world(os.path.join(scratch_dir("world"), "nope.yaml"))
        self.assertIn("nope.yaml", str(cm.exception))

    def test_external_planner_takes_rate_and_vmax_alone(self):
        with self.assertRaises(cmasim.WorldError) as cm:
            cmasim.load_world(small_world("{type: external, braking_distance: 2}"))
        self.assertRegex(str(cm.exception),
                         r"<string>:\d+:\d+: error: 'planner.braking_distance' does not apply "
                         r"to an external planner")

    def test_external_planner_bounds_are_checked(self):
        with self.assertRaises(cmasim.WorldError) as cm:
            cmasim.load_world(small_world("{type: external, vmax: -1}"))
        self.assertIn("vmax", str(cm.exception))

    def test_warnings_become_python_warnings(self):
        # A world without drones loads with no warning; nothing must be printed or raised.
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            cmasim.load_world(small_world())


if __name__ == "__main__":
    unittest.main()
