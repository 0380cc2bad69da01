"""The Python bindings (src/python), against figures the Rust tests hold:
the paper's example, the bundled UR5e plan, errors as exceptions."""

import concurrent.futures
import json
import math
import os

import numpy as np
import pytest

import tangent

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLAN = os.path.join(ROOT, "examples", "scenes", "ur5e_plan.json")


def test_the_papers_example_solves_to_its_time():
    s = tangent.solve([15.0, 10.0], [-1.0, 4.0], 1.0)
    assert s.dim == 2
    assert abs(s.T - 12.6413) < 1e-4
    p, v, a = s.state(0.0)
    assert np.allclose(p, [15.0, 10.0], atol=1e-12) and np.allclose(v, [-1.0, 4.0], atol=1e-12)
    assert abs(math.hypot(*a) - 1.0) < 1e-12
    d = s.sample(100.0)
    rows = int(math.floor(s.T * 100.0)) + 2
    assert d["t"].shape == (rows,) and d["position"].shape == (rows, 2)
    assert d["t"][-1] == s.T
    assert np.all(np.diff(d["t"]) > 0)
    assert np.abs(d["position"][-1]).max() < 1e-9 and np.abs(d["velocity"][-1]).max() < 1e-9
    assert np.allclose(np.linalg.norm(d["acceleration"][:-1], axis=1), 1.0)


@pytest.mark.parametrize(
    "w0, z0, rbar",
    [([1.0], [1.0, 2.0], 1.0), ([float("nan"), 0.0], [0.0, 0.0], 1.0), ([1.0, 0.0], [0.0, 1.0], -1.0),
     ([1.0, 0.0, 0.0, 0.0], [0.0] * 4, 1.0), ([1.0], [0.0], 0.0)],
)
def test_bad_problems_raise_input_errors(w0, z0, rbar):
    with pytest.raises(tangent.InputError):
        tangent.solve(w0, z0, rbar)
    assert issubclass(tangent.InputError, tangent.TangentError)


def test_the_bundled_plan_goes_around_the_post_re_timed():
    planner = tangent.Planner(PLAN)
    assert planner.joint_names[0] == "shoulder_pan_joint"
    plan = planner.plan()
    assert plan.status == "ok" and plan.reason is None and plan.timing == "optimal"
    # The README's figures.
    assert abs(plan.T - 0.5256) < 5e-5 and abs(plan.T_law - 0.7513) < 5e-5
    assert len(plan.via) == 1
    d = plan.sample(1000.0)
    rows = d["t"].shape[0]
    assert d["q"].shape == (rows, 6) and d["position"].shape == (rows, 3)
    assert np.allclose(d["q"][0], [0.3, -1.6, 1.8, -1.8, -1.57, 0.0], atol=1e-12)
    assert np.allclose(d["position"][-1], [0.414, -0.268, 0.413], atol=1e-9)
    assert np.abs(d["velocity"][-1]).max() < 1e-9 and np.abs(d["qd"][-1]).max() < 1e-9
    assert np.abs(d["qd"]).max() <= math.pi  # the URDF's velocity limits
    assert np.abs(d["qdd"]).max() <= 40.0  # the plan file's joint_accel
    # One instant equals that row of the samples.
    k = rows // 3
    at = plan.at(float(d["t"][k]))
    assert at["q"] == list(d["q"][k]) and at["position"] == list(d["position"][k])
    # The law's timing, asked for by a move field.
    law = planner.plan({"timing": "law"})
    assert law.timing == "law" and abs(law.T - law.T_law) < 1e-12 and law.T > plan.T


def test_moves_that_cannot_be_made_are_statuses_and_bad_ones_errors():
    planner = tangent.Planner(PLAN)
    far = planner.plan({"goal": {"position": [3.0, 0.0, 0.4]}, "search": {"enabled": False}})
    assert far.status == "unreachable" and far.T is None and "tracking" in far.reason
    with pytest.raises(tangent.TangentError):
        far.sample(1000.0)
    with pytest.raises(tangent.InputError, match="not a move field"):
        planner.plan({"robot": "other.urdf"})
    with pytest.raises(tangent.InputError, match="rate"):
        planner.plan().sample(-1.0)
    with pytest.raises(tangent.InputError):
        tangent.Planner("/no/such/plan.json")
    with pytest.raises(tangent.InputError, match="JSON"):
        tangent.Planner.from_json("{", ".")


def test_planning_releases_the_gil_and_threads_agree():
    planner = tangent.Planner(PLAN)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda _: planner.plan({"timing": "law"}).T, range(4)))
    assert len(set(results)) == 1


def test_figures_and_the_view_are_text_to_save():
    sol = tangent.solve([15.0, 10.0], [-1.0, 4.0], 1.0)
    svg = sol.figure()
    assert svg.startswith("<svg") and "T = 12.6413 s" in svg
    # One red shaft per mark (26 at 0.5 s over 12.64 s) and the legend's.
    assert svg.count('stroke="#FF0000" stroke-width="2" points="') == 2 * 26 + 1
    assert sol.figure(marks=5).count("<polyline") < svg.count("<polyline")
    with pytest.raises(tangent.InputError, match="every"):
        sol.figure(every=0.0)
    with pytest.raises(tangent.InputError, match="not both"):
        sol.figure(every=0.5, marks=3)
    planner = tangent.Planner(PLAN)
    plan = planner.plan()
    figure = planner.figure(plan)
    assert figure.startswith("<svg") and "clearance along the path" in figure
    page = planner.view(plan, frames=20, title="ur5e")
    start = page.index('id="tangent-data">') + len('id="tangent-data">')
    data = json.loads(page[start:page.index("</script>", start)])
    assert len(data["times"]) == 20 and data["mark"]["kind"] == "closest_approach"
    with pytest.raises(tangent.InputError, match="frames"):
        planner.view(plan, frames=1)
    far = planner.plan({"goal": {"position": [3.0, 0.0, 0.4]}, "search": {"enabled": False}})
    with pytest.raises(tangent.TangentError, match="no path"):
        planner.figure(far)
    assert '"status":"unreachable"' in planner.view(far)
