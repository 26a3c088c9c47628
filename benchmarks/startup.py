"""Start-up cost of a control program: from interpreter start to the first solve of
``from generated import ur5; ur5.ik(T)``, with a warm and with a cold numba cache.

Run from the repository root:

    PYTHONPATH=. python benchmarks/startup.py [--repeats 5] [--cold-repeats 2] [--module ur5] [--out benchmarks/results]

Every measurement is a fresh `python` process started from here (cwd = the repository root,
PYTHONPATH=.); its wall time, from spawn to exit, is taken with time.perf_counter around
subprocess.run, and the child also reports its own stamps (imports, first solve).
- baselines: `python -c "pass"` and `python -c "import numba"` (numba's own import; numpy included);
- warm: NUMBA_CACHE_DIR = one tmp dir, filled by an untimed first run, then --repeats timed runs;
- cold: NUMBA_CACHE_DIR = a new empty tmp dir per run: the first compile of the solve path;
- compiled twin: `ikgen compile generated/<module>.py` once (timed: the ahead-of-time compile), then
  --repeats runs of `ikgen.load("generated/<module>.py", compiled=True).ik(T)`, which must not
  import numba (checked in the child).
T is a fixed reachable pose passed on the command line (computing it with ur5.robot.fk would
compile the fk kernel too). Target, reported only: warm start to first solve <= 0.3 s.

    PYTHONPATH=. python benchmarks/startup.py --no-compiled    # skip the twin (no C compiler)
Writes benchmarks/results/startup.md and startup.json (or --out DIR).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import _common
import numpy as np

ROOT = _common.ROOT
TARGET_S = 0.3

CHILD = r"""
import time
t0 = time.perf_counter()
import json, sys
import numpy as np
t1 = time.perf_counter()
import numba
t2 = time.perf_counter()
from generated import {module} as robot_module
t3 = time.perf_counter()
T = np.array(json.loads(sys.argv[1]))
res = robot_module.ik(T)
t4 = time.perf_counter()
print(json.dumps({{"numpy_s": t1 - t0, "numba_s": t2 - t1, "generated_import_s": t3 - t2, "first_ik_s": t4 - t3,
                  "in_process_s": t4 - t0, "converged": bool(res.converged)}}))
"""

CHILD_TWIN = r"""
import time
t0 = time.perf_counter()
import json, sys
import numpy as np
t1 = time.perf_counter()
import ikgen
robot = ikgen.load("generated/{module}.py", compiled=True)
t2 = time.perf_counter()
T = np.array(json.loads(sys.argv[1]))
res = robot.ik(T)
t3 = time.perf_counter()
print(json.dumps({{"numpy_s": t1 - t0, "numba_s": 0.0, "generated_import_s": t2 - t1, "first_ik_s": t3 - t2,
                  "in_process_s": t3 - t0, "converged": bool(res.converged), "numba_imported": "numba" in sys.modules}}))
"""


def run(args, env, parse=True):
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr.strip()[-500:])
    out = json.loads(proc.stdout.strip().splitlines()[-1]) if parse else {}
    out["wall_s"] = wall
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cold-repeats", type=int, default=2)
    ap.add_argument("--module", default="ur5", help="a module of generated/ (default ur5)")
    ap.add_argument("--no-compiled", action="store_true", help="skip the compiled twin")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    t_start = time.perf_counter()
    report = _common.Report("startup", f"Start-up: interpreter start to the first `{args.module}.ik(T)`")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("NUMBA_CACHE_DIR", None)
    tmp = tempfile.mkdtemp(prefix="ikgen-bench-startup-")

    # the target: FK of a fixed configuration, in a throwaway process with its own cache
    code_T = (f"import json, numpy as np\nfrom generated import {args.module} as m\n"
              "r = m.robot\nq = r.random_q(np.random.default_rng(0))\nprint(json.dumps({'T': r.fk(q).tolist()}))")
    T = run(["-c", code_T], dict(env, NUMBA_CACHE_DIR=os.path.join(tmp, "fk")))["T"]
    child = CHILD.format(module=args.module)

    results = {"pass": [], "import_numba": [], "import_numpy": [], "warm": [], "cold": [], "twin": []}
    for _ in range(args.repeats):
        results["pass"].append(run(["-c", "pass"], env, parse=False)["wall_s"])
        results["import_numba"].append(run(["-c", "import numba"], env, parse=False)["wall_s"])
        results["import_numpy"].append(run(["-c", "import numpy"], env, parse=False)["wall_s"])
    warm_env = dict(env, NUMBA_CACHE_DIR=os.path.join(tmp, "warm"))
    first = run(["-c", child, json.dumps(T)], warm_env)  # fills the warm cache
    for _ in range(args.repeats):
        results["warm"].append(run(["-c", child, json.dumps(T)], warm_env))
    for k in range(args.cold_repeats):
        results["cold"].append(run(["-c", child, json.dumps(T)], dict(env, NUMBA_CACHE_DIR=os.path.join(tmp, f"cold{k}"))))

    twin_compile_s = None
    if not args.no_compiled:
        twin_env = dict(env, IKGEN_CACHE_DIR=os.path.join(tmp, "twin"), NUMBA_CACHE_DIR=os.path.join(tmp, "twin-numba"))
        twin_compile_s = run(["-m", "ikgen", "compile", f"generated/{args.module}.py", "--quiet"], twin_env,
                             parse=False)["wall_s"]
        child_twin = CHILD_TWIN.format(module=args.module)
        for _ in range(args.repeats):
            out = run(["-c", child_twin, json.dumps(T)], twin_env)
            if out["numba_imported"]:
                raise RuntimeError("the compiled twin's process imported numba")
            results["twin"].append(out)

    def med(values):
        return float(np.median(values))

    rows = [("`python -c pass` (interpreter alone)", f"{med(results['pass']):.3f}", "-", "-", "-", "-"),
            ("`python -c \"import numba\"` (numba's own import, with numpy)", f"{med(results['import_numba']):.3f}",
             "-", "-", "-", "-"),
            ("`python -c \"import numpy\"`", f"{med(results['import_numpy']):.3f}", "-", "-", "-", "-")]
    runs = [(f"`from generated import {args.module}; {args.module}.ik(T)`, warm numba cache", "warm"),
            (f"`from generated import {args.module}; {args.module}.ik(T)`, cold numba cache (first compile)", "cold")]
    if results["twin"]:
        runs.append((f"`ikgen.load(\"generated/{args.module}.py\", compiled=True).ik(T)`, compiled twin (no numba)",
                     "twin"))
    for name, key in runs:
        rs = results[key]
        rows.append((name,
                     f"{med([r['wall_s'] for r in rs]):.3f}", f"{med([r['numpy_s'] + r['numba_s'] for r in rs]):.3f}",
                     f"{med([r['generated_import_s'] for r in rs]):.3f}", f"{med([r['first_ik_s'] for r in rs]):.3f}",
                     "yes" if all(r["converged"] for r in rs) else "NO"))
    report.line(f"Medians over {args.repeats} runs ({args.cold_repeats} for the cold cache); every run is a fresh "
                "process; 'wall' is spawn to exit as seen by the parent, the other columns are the child's own stamps.")
    report.line()
    report.table(["process", "wall s", "import numpy + numba s", "import / load the module s",
                  "first ik s", "converged"], rows)
    warm = med([r["wall_s"] for r in results["warm"]])
    report.line(f"- target: start to first solve with a warm cache <= {TARGET_S} s: numba JIT {warm:.3f} s "
                f"({'met' if warm <= TARGET_S else 'NOT met'}; of which interpreter + `import numba` "
                f"{med(results['import_numba']):.3f} s)")
    if results["twin"]:
        twin = med([r["wall_s"] for r in results["twin"]])
        report.line(f"- compiled twin: {twin:.3f} s ({'met' if twin <= TARGET_S else 'NOT met'}; interpreter + "
                    f"`import numpy` {med(results['import_numpy']):.3f} s); `ikgen compile` took "
                    f"{twin_compile_s:.1f} s (cold numba cache: the JIT compile of the kernels, then pycc and gcc)")
    report.line(f"- the run that filled the warm cache took {first['wall_s']:.2f} s")
    info = _common.machine_info()
    for line in _common.machine_lines(info):
        report.line(line)
    report.line(f"- wall time of the script: {time.perf_counter() - t_start:.0f} s")
    report.save({"benchmark": "startup", "argv": sys.argv[1:], "machine": info, "module": args.module, "target": T,
                 "runs": results, "fill_warm_cache_run": first, "twin_compile_s": twin_compile_s,
                 "target_s": TARGET_S}, args.out)


if __name__ == "__main__":
    main()
