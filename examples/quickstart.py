# Quick start: load a world, step it, read the state, render a frame.
import cmasim

world = cmasim.load_world(seed=3)  # the default world; or a path, or YAML text
sim = cmasim.Simulation(world)
while not sim.done and sim.t < 5.0:
    sim.step(24)  # 0.1 s at 240 Hz; the GIL is released meanwhile
    p = sim.drones.position  # (N, 3) read-only view, no copy
print(f"t = {sim.t:.1f} s, mean drone position {p.mean(axis=0).round(2)}")
image = sim.render("overview", 320, 240)  # (240, 320, 3) uint8
