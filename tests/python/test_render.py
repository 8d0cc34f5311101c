"""Simulation.render and Simulation.depth (OSMesa, off-screen)."""

import unittest

import numpy as np

import cmasim
from helpers import small_world


class Render(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sim = cmasim.Simulation(cmasim.load_world(small_world()))
        cls.sim.step(24)

    def test_rgb(self):
        img = self.sim.render("overview", 160, 120)
        self.assertEqual((img.shape, img.dtype), ((120, 160, 3), np.uint8))
        self.assertTrue(img.flags.writeable)  # a fresh image, the caller's
        self.assertGreater(img.std(), 5)  # not one flat colour
        top = self.sim.render("top", 64, 48)
        self.assertEqual(top.shape, (48, 64, 3))

    def test_depth(self):
        z = self.sim.depth("overview", 160, 120)
        self.assertEqual((z.shape, z.dtype), ((120, 160), np.float32))
        hit = z[z > 0]
        # The floor and the far walls (walls between the camera and the room are not drawn).
        self.assertGreater(hit.size, 0.25 * z.size)
        # Nothing is farther than the room's far corner from the overview camera.
        self.assertLess(hit.max(), 40.0)

    def test_depth_of_a_known_wall(self):
        # Looking straight along +x from x = 1 at the wall x = 8 (arena 8 x 6 x 4): 7 m.
        cam = {"position": [1.0, 3.0, 3.5], "look_at": [8.0, 3.0, 3.5], "fov": 10}
        z = self.sim.depth(cam, 32, 32)
        self.assertAlmostEqual(float(z[16, 16]), 7.0, delta=0.01)

    def test_bad_cameras(self):
        with self.assertRaisesRegex(ValueError, "unknown camera 'nope'.*overview"):
            self.sim.render("nope", 32, 32)
        with self.assertRaisesRegex(ValueError, "look_at"):
            self.sim.render({"position": [1, 1, 1]}, 32, 32)
        with self.assertRaises(ValueError):
            self.sim.render("overview", 0, 32)

    def test_default_size_is_the_worlds(self):
        img = self.sim.render()
        self.assertEqual(img.shape, (480, 640, 3))


if __name__ == "__main__":
    unittest.main()
