# TOPP-RA reference for tangent's tests/data/toppra_ur5e.json (run outside
# the repository; CI does not run it). Input: the UR5e README move's joint
# path, exported at 1001 knots in s = t/T of the law (`s,q0..q5`).
import sys, json
import numpy as np
import toppra as ta
import toppra.constraint as constraint
import toppra.algorithm as algo
from importlib.metadata import version

data = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
ss, qs = data[:, 0], data[:, 1:]
path = ta.SplineInterpolator(ss, qs, bc_type="clamped")
vlim = np.array([[-np.pi, np.pi]] * 6)
out = {"toppra": version("toppra"), "numpy": version("numpy"), "scipy": version("scipy"), "runs": []}
for accel in [40.0]:
    alim = np.array([[-accel, accel]] * 6)
    for scheme_name, scheme in [("interpolation", constraint.DiscretizationType.Interpolation),
                                ("collocation", constraint.DiscretizationType.Collocation)]:
        for grid in [1001, 4001, 16001]:
            pc_vel = constraint.JointVelocityConstraint(vlim)
            pc_acc = constraint.JointAccelerationConstraint(alim, discretization_scheme=scheme)
            inst = algo.TOPPRA([pc_vel, pc_acc], path, gridpoints=np.linspace(0, 1, grid), solver_wrapper="seidel")
            traj = inst.compute_trajectory(0, 0)
            out["runs"].append({"joint_acceleration": accel, "joint_velocity": float(np.pi),
                                "discretization": scheme_name, "gridpoints": grid, "solver": "seidel",
                                "duration": float(traj.duration)})
print(json.dumps(out, indent=1))
