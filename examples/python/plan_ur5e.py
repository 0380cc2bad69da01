"""Plans the bundled UR5e move around the post from Python, re-timed within
the joint limits, and prints where each limit binds. Run after installing
the wheel (see the README): python examples/python/plan_ur5e.py"""

import os

import numpy as np

import tangent

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
planner = tangent.Planner(os.path.join(root, "examples", "scenes", "ur5e_plan.json"))
plan = planner.plan()
assert plan.status == "ok", plan.reason
samples = plan.sample(1000.0)
print(f"{plan.status}: T = {plan.T:.4f} s (the law's timing: {plan.T_law:.4f} s), via {plan.via}")
print(f"{len(samples['t'])} samples; peak joint speed {np.abs(samples['qd']).max():.4f} rad/s")
assert np.abs(samples["qd"]).max() <= np.pi
assert np.allclose(samples["position"][-1], [0.414, -0.268, 0.413], atol=1e-9)
