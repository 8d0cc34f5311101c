"""cmasim.run does what `cmasim run` does."""

import os
import unittest

import cmasim
from helpers import COMMITTED_SMALL_HASH, scratch_dir, small_world


class Run(unittest.TestCase):
    def test_outputs_and_summary(self):
        out = scratch_dir("run")
        s = cmasim.run(small_world(), out=out)
        self.assertTrue(s["complete"])
        self.assertEqual(s["out"], out)
        self.assertEqual(s["trajectory_sha256"], COMMITTED_SMALL_HASH)
        for f in ("trajectory.csv", "obstacles.csv", "events.csv", "summary.json", "scene.json",
                  "paths.png"):
            self.assertTrue(os.path.exists(os.path.join(out, f)), f)

    def test_refuses_to_overwrite_without_force(self):
        out = scratch_dir("force")
        cmasim.run(small_world(), out=out, duration=0.5)
        with self.assertRaisesRegex(ValueError, "already holds results; pass force=True"):
            cmasim.run(small_world(), out=out)
        s = cmasim.run(small_world(), out=out, force=True, duration=0.5)
        self.assertEqual(s["sim_time"], 0.5)

    def test_seed_override_and_exports(self):
        out = scratch_dir("exports")
        s = cmasim.run(small_world(), out=out, seed=12, duration=0.5, tum=True, mcap=True,
                       mcap_compression="lz4")
        self.assertEqual(s["seed"], 12)
        self.assertTrue(os.path.exists(os.path.join(out, "run.mcap")))
        self.assertTrue(os.path.isdir(os.path.join(out, "tum")))

    def test_frames(self):
        out = scratch_dir("frames")
        s = cmasim.run(small_world(), out=out, duration=0.2, frames=True, cameras=["top"])
        self.assertGreater(s["frames"], 0)
        self.assertTrue(os.listdir(os.path.join(out, "frames", "top")))

    def test_bad_arguments(self):
        with self.assertRaises(cmasim.WorldError):
            cmasim.run("duration: -1\narena: {size: [1, 1, 1]}\n", out=scratch_dir("bad"))
        with self.assertRaisesRegex(ValueError, "mcap_compression"):
            cmasim.run(small_world(), out=scratch_dir("bad2"), mcap_compression="gzip")
        with self.assertRaisesRegex(ValueError, "camera"):
            cmasim.run(small_world(), out=scratch_dir("bad3"), frames=True, cameras=["nope"])

    def test_a_linked_out_is_refused_however_it_ends(self):
        # Issue 26: out="LINK/" went around the refusal of a linked folder, and with force=True
        # removed the target's tum/ and frames/. Python goes through the CLI's C++ path.
        root = scratch_dir("linked")
        target = os.path.join(root, "target")
        os.makedirs(os.path.join(target, "tum"))
        with open(os.path.join(target, "tum", "keep.txt"), "w") as f:
            f.write("not cmasim's\n")
        link = os.path.join(root, "link")
        os.symlink("target", link)
        for out in (link, link + "/", link + "/.", link + "//"):
            for force in (False, True):
                with self.assertRaisesRegex(ValueError, "symbolic link"):
                    cmasim.run(small_world(), out=out, force=force, tum=True)
        self.assertEqual(sorted(os.listdir(target)), ["tum"])
        self.assertEqual(os.listdir(os.path.join(target, "tum")), ["keep.txt"])


if __name__ == "__main__":
    unittest.main()
