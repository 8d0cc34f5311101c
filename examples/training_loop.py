# A training loop in the Gymnasium shape: a linear policy improved by random search.
import numpy as np

from cmasim import envs

env = envs.FlockEnv(max_steps=120)  # 4 drones, 24 planner steps per simulated second
rng = np.random.default_rng(0)


def episode(weights, seed):
    obs, info = env.reset(seed=seed)
    total = 0.0
    while True:
        features = obs[:, 6:12]  # goal offset and nearest-obstacle offset, per drone
        action = np.tanh(features @ weights)  # (4, 3) in [-1, 1]
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total


weights = np.zeros((6, 3))
best = episode(weights, seed=0)
for iteration in range(3):
    trial = weights + 0.3 * rng.standard_normal(weights.shape)
    score = episode(trial, seed=0)
    if score > best:
        weights, best = trial, score
    print(f"iteration {iteration}: best return {best:.2f}")
env.close()
