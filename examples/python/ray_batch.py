"""Plans the records of a batch file (robot, scene and move per line, as
`tangent plan --batch` reads them) as Ray tasks over the Python bindings,
and checks that the results are the CLI's, record for record.

    python examples/python/ray_batch.py [BATCH.jsonl] [TANGENT_BINARY]

Ray runs a local instance here (CI); on a cluster, `ray.init(address=...)`
is the only change. The records stay independent: a bad one is an error
record, the rest go on."""

import json
import os
import subprocess
import sys

import ray

import tangent

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
batch = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "examples", "scenes", "batch.jsonl")
binary = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "target", "release", "tangent")
base_dir = os.path.dirname(os.path.abspath(batch))


@ray.remote
def plan_record(text):
    record = json.loads(text)
    rid = record.pop("id", None)
    try:
        plan = tangent.Planner.from_json(json.dumps(record), base_dir).plan()
        return {"id": rid, "status": plan.status, "T": plan.T}
    except tangent.TangentError as e:
        return {"id": rid, "error": str(e)}


records = [line for line in open(batch) if line.strip()]
ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
results = ray.get([plan_record.remote(r) for r in records])
ray.shutdown()

cli = subprocess.run([binary, "plan", "--batch", batch], capture_output=True, text=True)
lines = [json.loads(line) for line in cli.stdout.splitlines()]
assert len(lines) == len(results), (len(lines), len(results))
for ours, theirs in zip(results, lines):
    assert ours["id"] == theirs["id"], (ours, theirs)
    if "error" in ours:
        assert "error" in theirs, (ours, theirs)
    else:
        assert ours["status"] == theirs["status"] and ours["T"] == theirs["T"], (ours, theirs)
    print(ours)
errors = sum("error" in r for r in results)
print(f"{len(results)} records as Ray tasks, {errors} error records, the same as `tangent plan --batch`")
assert errors == 1
