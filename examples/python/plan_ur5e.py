"""Plans the bundled UR5e move around the post from Python, re-timed within
the joint limits, checks the samples, and writes the plan's figure and its
3-D page. Run after installing the wheel (see the README):
python examples/python/plan_ur5e.py [OUTPUT_DIR] (default: a temporary
folder)"""

import os
import sys
import tempfile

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

# The figure (tip, joints against their limits, clearance) and the 3-D page.
out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="tangent-")
figure, page = os.path.join(out, "ur5e_plan.svg"), os.path.join(out, "ur5e_plan.html")
with open(figure, "w") as f:
    f.write(planner.figure(plan))
with open(page, "w") as f:
    f.write(planner.view(plan, title="ur5e_plan"))
assert open(figure).read().startswith("<svg") and "tangent-data" in open(page).read()
print(f"wrote {figure} and {page}")
