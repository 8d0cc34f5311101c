"""cmasim.envs: the contract Gymnasium's and PettingZoo's checkers test."""

import unittest

import numpy as np

import cmasim
from cmasim import envs
from helpers import small_world


class BoxSpace(unittest.TestCase):
    def test_the_interface(self):
        b = envs.Box(-1.0, 1.0, shape=(4, 3), dtype=np.float32)
        self.assertEqual((b.shape, b.dtype), ((4, 3), np.dtype(np.float32)))
        b.seed(3)
        x = b.sample()
        self.assertIn(x, b)
        self.assertTrue(b.contains(x))
        self.assertFalse(b.contains(x * 3))
        self.assertFalse(b.contains(np.zeros((3, 3), np.float32)))
        b.seed(3)
        np.testing.assert_array_equal(b.sample(), x)
        u = envs.Box(np.array([0.0, -np.inf]), np.array([1.0, np.inf]))
        self.assertEqual(u.shape, (2,))
        self.assertFalse(u.is_bounded())
        self.assertIn(u.sample(), u)


class FlockEnvContract(unittest.TestCase):
    def setUp(self):
        self.env = envs.FlockEnv(render_mode="rgb_array")

    def tearDown(self):
        self.env.close()

    def test_spaces(self):
        self.assertEqual(self.env.observation_space.shape, (4, envs.OBS_SIZE))
        self.assertEqual(self.env.action_space.shape, (4, 3))
        self.assertEqual(self.env.observation_space.dtype, np.float32)

    def test_reset_and_step_types(self):
        obs, info = self.env.reset(seed=0)
        self.assertIsInstance(obs, np.ndarray)
        self.assertIsInstance(info, dict)
        self.assertIn(obs, self.env.observation_space)
        obs, reward, terminated, truncated, info = self.env.step(self.env.action_space.sample())
        self.assertIsInstance(obs, np.ndarray)
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertIsInstance(truncated, bool)
        self.assertIsInstance(info, dict)
        self.assertIn(obs, self.env.observation_space)

    def test_same_seed_same_observations(self):
        self.env.action_space.seed(1)
        actions = [self.env.action_space.sample() for _ in range(20)]
        runs = []
        for _ in range(2):
            obs, _ = self.env.reset(seed=42)
            trace = [obs]
            for a in actions:
                trace.append(self.env.step(a)[0])
            runs.append(np.array(trace))
        np.testing.assert_array_equal(runs[0], runs[1])
        other, _ = self.env.reset(seed=43)
        self.assertFalse(np.array_equal(other, runs[0][0]))  # the obstacles moved

    def test_unseeded_resets_continue_the_seeded_generator(self):
        a = envs.FlockEnv()
        b = envs.FlockEnv()
        a.reset(seed=5)
        b.reset(seed=5)
        np.testing.assert_array_equal(a.reset()[0], b.reset()[0])

    def test_one_step_is_one_planner_period(self):
        self.env.reset(seed=0)
        self.env.step(np.zeros((4, 3), np.float32))
        self.assertEqual(self.env.sim.tick, 10)  # 240 Hz physics, 24 Hz planner
        self.env.step(np.zeros((4, 3), np.float32))
        self.assertEqual(self.env.sim.tick, 20)

    def test_actions_in_vmax_units(self):
        self.env.reset(seed=0)
        self.env.step(np.tile([1.0, 1.0, 0.0], (4, 1)))  # longer than 1: scaled back
        v = self.env.sim.drones.setpoint
        np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.5)
        with self.assertRaises(ValueError):
            self.env.step(np.zeros((3, 3)))

    def test_flying_to_the_goal_is_rewarded_and_terminates(self):
        obs, _ = self.env.reset(seed=0)
        total, steps = 0.0, 0
        while True:
            to_goal = obs[:, 6:9]
            a = to_goal / np.maximum(1.0, np.linalg.norm(to_goal, axis=1, keepdims=True))
            obs, r, terminated, truncated, info = self.env.step(a)
            total += r
            steps += 1
            if terminated or truncated:
                break
        self.assertGreater(total, 5.0)  # most of the ~9 m to the goal, per drone
        self.assertTrue(terminated or truncated)

    def test_truncation_at_max_steps(self):
        env = envs.FlockEnv(max_steps=3)
        env.reset(seed=0)
        results = [env.step(np.zeros((4, 3)))[3] for _ in range(3)]
        self.assertEqual(results, [False, False, True])

    def test_render(self):
        self.env.reset(seed=0)
        img = self.env.render()
        self.assertEqual((img.shape, img.dtype), ((240, 320, 3), np.uint8))
        self.assertIsNone(envs.FlockEnv().render())

    def test_needs_an_external_community(self):
        with self.assertRaisesRegex(ValueError, "external"):
            envs.FlockEnv(world=small_world())


class ParallelContract(unittest.TestCase):
    def setUp(self):
        self.env = envs.FlockParallelEnv()

    def test_agents_and_spaces(self):
        self.assertEqual(self.env.possible_agents, [f"agents_{k}" for k in range(4)])
        for a in self.env.possible_agents:
            self.assertEqual(self.env.observation_space(a).shape, (envs.OBS_SIZE,))
            self.assertEqual(self.env.action_space(a).shape, (3,))
            self.assertIs(self.env.observation_space(a), self.env.observation_spaces[a])
        self.assertEqual(self.env.max_num_agents, 4)

    def test_reset_and_step_types(self):
        obs, infos = self.env.reset(seed=0)
        self.assertEqual(set(obs), set(self.env.agents))
        self.assertEqual(set(infos), set(self.env.agents))
        for a, o in obs.items():
            self.assertIn(o, self.env.observation_space(a))
        actions = {a: self.env.action_space(a).sample() for a in self.env.agents}
        obs, rewards, terms, truncs, infos = self.env.step(actions)
        for d in (obs, rewards, terms, truncs, infos):
            self.assertEqual(set(d), set(actions))
        self.assertTrue(all(isinstance(r, float) for r in rewards.values()))
        self.assertTrue(all(isinstance(t, bool) for t in terms.values()))
        for a, o in obs.items():
            self.assertIn(o, self.env.observation_space(a))

    def test_same_seed_same_observations(self):
        a = self.env.reset(seed=9)[0]
        b = self.env.reset(seed=9)[0]
        for k in a:
            np.testing.assert_array_equal(a[k], b[k])

    def test_stacked_equals_dicts(self):
        other = envs.FlockParallelEnv()
        obs_s, _ = other.reset_stacked(seed=2)
        obs_d, _ = self.env.reset(seed=2)
        np.testing.assert_array_equal(obs_s, np.stack([obs_d[a] for a in self.env.agents]))
        rng = np.random.default_rng(0)
        for _ in range(5):
            act = rng.uniform(-1, 1, (4, 3))
            o_s, r_s, te_s, tr_s, _ = other.step_stacked(act)
            o_d, r_d, te_d, tr_d, _ = self.env.step(
                {a: act[i] for i, a in enumerate(self.env.possible_agents)})
            np.testing.assert_array_equal(o_s, np.stack([o_d[a] for a in o_d]))
            np.testing.assert_array_equal(r_s, [r_d[a] for a in r_d])

    def test_agents_leave_when_done_and_the_episode_ends(self):
        env = envs.FlockParallelEnv(max_steps=4)
        env.reset(seed=0)
        for k in range(4):
            obs, rewards, terms, truncs, infos = env.step(
                {a: np.zeros(3) for a in env.agents})
        self.assertTrue(all(truncs.values()))
        self.assertEqual(env.agents, [])
        with self.assertRaises(RuntimeError):
            env.step({})


class WorldsOfYourOwn(unittest.TestCase):
    def test_an_env_on_a_world_with_a_builtin_community_beside(self):
        text = small_world().replace(
            "communities:\n",
            "communities:\n  - {name: rl, model: crazyflie2, count: 2, start: [1, 4, 1], "
            "spacing: 0.5, goal: [6, 1, 2], planner: {type: external, rate: 48, vmax: 1}}\n")
        env = envs.FlockEnv(world=cmasim.load_world(text), community="rl")
        obs, _ = env.reset(seed=1)
        self.assertEqual(obs.shape, (2, envs.OBS_SIZE))
        env.step(np.zeros((2, 3)))
        self.assertEqual(env.sim.tick, 5)


if __name__ == "__main__":
    unittest.main()
