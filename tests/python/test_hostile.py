"""Hostile and careless arguments to the Python module (issue 26, docs/python.md): each is a
clear TypeError or ValueError naming the argument, never pybind11's "Unable to cast", never a
silent default; and contacts() is safe to read from another thread while step() runs."""

import threading
import unittest

import numpy as np

import cmasim
from cmasim import envs
from helpers import EXTERNAL, small_world

# Spheres bouncing in a small box: contacts start at nearly every tick.
BOUNCING = """\
name: bouncing
seed: 5
duration: 60
arena: {size: [2, 2, 2]}
obstacles:
  - {random: {count: 40, shape: sphere, radius: 0.1, speed: [3, 5]}}
"""


class Setpoints(unittest.TestCase):
    def setUp(self):
        self.sim = cmasim.Simulation(cmasim.load_world(small_world(EXTERNAL)))
        self.ok = np.zeros((3, 3))

    def test_a_community_that_is_not_a_name_or_an_index(self):
        for bad in (0.0, 1.5, None, [0], b"alpha"):
            with self.assertRaises(TypeError) as e:
                self.sim.set_setpoints(bad, self.ok)
            self.assertIn("community must be", str(e.exception))
            self.assertNotIn("Unable to cast", str(e.exception))
        for bad in (2**70, -2**70, -1, 1):
            with self.assertRaises(IndexError) as e:
                self.sim.set_setpoints(bad, self.ok)
            self.assertIn("out of range", str(e.exception))
        self.sim.set_setpoints(np.int64(0), self.ok)  # a numpy integer is an index
        with self.assertRaises(TypeError):
            self.sim.next_plan_tick(0.0)

    def test_setpoints_of_the_wrong_shape_name_the_shape(self):
        for bad in (0.0, "fast", None, np.zeros((3, 2)), np.zeros(9)):
            with self.assertRaises(ValueError) as e:
                self.sim.set_setpoints(0, bad)
            self.assertIn("shape (3, 3)", str(e.exception))
            self.assertIn("got", str(e.exception))


class Cameras(unittest.TestCase):
    def setUp(self):
        self.sim = cmasim.Simulation(cmasim.load_world(small_world()))

    def test_non_finite_or_huge_numbers_are_refused(self):
        for key in ("position", "look_at", "up"):
            for bad in (np.nan, np.inf, -np.inf, 1e308, 2e9):
                cam = {"position": [4, -5, 3], "look_at": [4, 3, 1], "up": [0, 0, 1]}
                cam[key] = [bad, 0, 1]
                with self.assertRaises(ValueError, msg=f"{key} {bad}") as e:
                    self.sim.render(cam, 32, 24)
                self.assertIn(key, str(e.exception))
                with self.assertRaises(ValueError):
                    self.sim.depth(cam, 32, 24)
        with self.assertRaises(ValueError):
            self.sim.render({"position": [4, -5, 3], "look_at": [4, 3, 1], "fov": np.nan}, 32, 24)

    def test_wrong_types_are_type_errors(self):
        with self.assertRaises(TypeError) as e:
            self.sim.render({"position": ["a", 0, 1], "look_at": [4, 3, 1]}, 32, 24)
        self.assertIn("position", str(e.exception))
        with self.assertRaises(TypeError):
            self.sim.render({"position": [4, -5, 3], "look_at": [4, 3, 1], "fov": "wide"}, 32, 24)
        with self.assertRaises(TypeError):
            self.sim.render(3, 32, 24)
        with self.assertRaises(ValueError):
            self.sim.render({"position": [4, -5], "look_at": [4, 3, 1]}, 32, 24)
        with self.assertRaises(ValueError):
            self.sim.render({"position": "abc", "look_at": [4, 3, 1]}, 32, 24)

    def test_a_good_camera_still_renders(self):
        image = self.sim.render({"position": [4, -5, 3], "look_at": [4, 3, 1]}, 32, 24)
        self.assertEqual(image.shape, (24, 32, 3))


class Seeds(unittest.TestCase):
    def test_seeds_out_of_range_name_the_range(self):
        for bad in (2**64, 2**70, -1):
            with self.assertRaises(ValueError) as e:
                cmasim.load_world(small_world(), seed=bad)
            self.assertIn("[0, 2^64 - 1]", str(e.exception))
            with self.assertRaises(ValueError) as e:
                cmasim.load_world(small_world()).reload(seed=bad)
            self.assertIn("[0, 2^64 - 1]", str(e.exception))
        with self.assertRaises(TypeError) as e:
            cmasim.load_world(small_world(), seed=1.5)
        self.assertIn("seed must be an integer", str(e.exception))
        self.assertEqual(cmasim.load_world(small_world(), seed=2**64 - 1).seed, 2**64 - 1)
        self.assertEqual(cmasim.load_world(small_world(), seed=np.uint64(7)).seed, 7)

    def test_environments_refuse_them_before_resetting(self):
        env = envs.FlockEnv()
        for bad in (2**64, 2**70, -1):
            with self.assertRaises(ValueError) as e:
                env.reset(seed=bad)
            self.assertIn("[0, 2^64 - 1]", str(e.exception))
        with self.assertRaises(TypeError):
            env.reset(seed="7")
        self.assertIsNone(env.sim)  # nothing was reset
        env.reset(seed=2**64 - 1)
        self.assertEqual(env.sim.world.seed, 2**64 - 1)
        penv = envs.FlockParallelEnv()
        with self.assertRaises(ValueError) as e:
            penv.reset(seed=2**70)
        self.assertIn("[0, 2^64 - 1]", str(e.exception))


class Actions(unittest.TestCase):
    def test_huge_actions_are_scaled_back_not_zeroed(self):
        env = envs.FlockEnv()
        env.reset(seed=1)
        vmax = env.sim.world.communities[0]["vmax"]
        for big in (1e308, -1e308, 1e200):
            env.step(np.full((4, 3), big))
            # Scaled back to length 1, as documented: vmax along the diagonal.
            np.testing.assert_allclose(env.sim.drones.setpoint,
                                       np.full((4, 3), np.sign(big) * vmax / np.sqrt(3)))
        a = np.zeros((4, 3))
        a[0] = [1e308, 0, -1e308]
        a[1] = [1e308, 1.0, 0]
        env.step(a)
        s = env.sim.drones.setpoint
        np.testing.assert_allclose(s[0], [vmax / np.sqrt(2), 0, -vmax / np.sqrt(2)])
        np.testing.assert_allclose(s[1], [vmax, 0, 0], atol=1e-12)
        np.testing.assert_allclose(s[2:], 0)

    def test_non_finite_actions_raise(self):
        env = envs.FlockEnv()
        env.reset(seed=1)
        for bad in (np.nan, np.inf, -np.inf):
            with self.assertRaises(ValueError):
                env.step(np.full((4, 3), bad))


class ContactsAcrossThreads(unittest.TestCase):
    def test_contacts_read_while_stepping_are_the_last_steps(self):
        """While step() runs (the GIL released), another thread's contacts() is the list of
        the step before, or, once it has ended, of that step: never a list being filled."""
        sim = cmasim.Simulation(cmasim.load_world(BOUNCING))
        stepping = threading.Event()
        stop = threading.Event()
        reads = []  # (step number, the list read), taken while a step ran
        step_no = [0]

        def reader():
            while not stop.is_set():
                if not stepping.is_set():
                    continue
                k = step_no[0]
                got = sim.contacts()
                if step_no[0] == k:  # else a whole step ended meanwhile: not this check's
                    reads.append((k, got))

        lists = [sim.contacts()]
        t = threading.Thread(target=reader)
        t.start()
        try:
            for k in range(1, 41):
                step_no[0] = k
                stepping.set()
                sim.step(48)
                stepping.clear()
                lists.append(sim.contacts())
        finally:
            stop.set()
            t.join()
        self.assertGreater(sum(len(c) for c in lists), 100)  # the world does bounce
        self.assertGreater(len(reads), 40)
        for k, got in reads:
            self.assertIn(got, (lists[k - 1], lists[k]), f"a read during step {k}")
            for kind, a, b in got:
                self.assertIn(kind, ("obstacle-obstacle", "obstacle-arena"))


if __name__ == "__main__":
    unittest.main()
