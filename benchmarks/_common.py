"""Shared helpers of the benchmark scripts: machine info, tables, results files.

Not a benchmark itself. Importing it pins the BLAS libraries to one thread (the protocol of
benchmarks/PROTOCOL.md: one process, BLAS threads = 1) unless the caller set them already,
so import it before numpy.
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
PEER_DISTRIBUTIONS = ("roboticstoolbox-python", "pytracik", "ikpy", "pin", "example-robot-data", "scipy", "EAIK",
                      "ik-geo")


def _version(dist):
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def cpu_model():
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def git_commit():
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                             timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "ikgen"], cwd=ROOT, capture_output=True,
                               text=True, timeout=10).stdout.strip()
        return out.stdout.strip() + ("+dirty-ikgen" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def machine_info():
    """Everything a reader needs to judge the numbers: CPU, cores, versions, thread settings."""
    import numba
    import numpy
    import sympy

    try:
        load = os.getloadavg()
    except OSError:
        load = None
    return {
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "cpu_model": cpu_model(),
        "cores_os": os.cpu_count(),
        "cores_usable": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count(),
        "load_average_1_5_15": load,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
        "llvmlite": _version("llvmlite"),
        "sympy": sympy.__version__,
        "ikgen_git_commit": git_commit(),
        "peers": {d: _version(d) for d in PEER_DISTRIBUTIONS},
        "env": {k: os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                                               "NUMBA_NUM_THREADS", "NUMBA_CACHE_DIR", "IKGEN_CACHE_DIR")},
        "numba_threads": numba.get_num_threads(),
        "numba_config_threads": numba.config.NUMBA_NUM_THREADS,
        "numba_threading_layer": _threading_layer(),
    }


def _threading_layer():
    import numba

    try:
        return numba.threading_layer()
    except ValueError:  # no parallel code has run yet
        return None


def machine_lines(info):
    peers = ", ".join(f"{k} {v}" for k, v in info["peers"].items() if v) or "none"
    missing = ", ".join(k for k, v in info["peers"].items() if not v)
    lines = [
        f"- machine: {info['cpu_model']}, {info['cores_usable']} usable cores, load average "
        f"{info['load_average_1_5_15']} (shared machine: absolute times drift 10-40 % between runs)",
        f"- Python {info['python']}, numpy {info['numpy']}, numba {info['numba']} "
        f"({info['numba_threads']} threads), sympy {info['sympy']}; ikgen {info['ikgen_git_commit']}",
        f"- peers installed: {peers}" + (f"; not installed: {missing}" if missing else ""),
        f"- env: {', '.join(f'{k}={v}' for k, v in info['env'].items() if v is not None)}",
    ]
    return lines


class Report:
    """Prints markdown as it goes and keeps it, for benchmarks/results/<name>.md."""

    def __init__(self, name, title):
        self.name = name
        self.lines = [f"# {title}", ""]
        print(self.lines[0] + "\n", flush=True)

    def line(self, text=""):
        self.lines.append(text)
        print(text, flush=True)

    def table(self, header, rows, align=None):
        align = align or ["---"] + ["---:"] * (len(header) - 1)
        self.line("| " + " | ".join(header) + " |")
        self.line("|" + "|".join(align) + "|")
        for row in rows:
            self.line("| " + " | ".join(str(c) for c in row) + " |")
        self.line()

    def save(self, data, out_dir=None):
        out_dir = Path(out_dir) if out_dir else RESULTS
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / f"{self.name}.md").write_text("\n".join(self.lines) + "\n", encoding="utf-8")
        (out_dir / f"{self.name}.json").write_text(json.dumps(data, indent=1, default=_jsonable) + "\n",
                                                   encoding="utf-8")
        print(f"wrote {out_dir / (self.name + '.md')} and {self.name}.json", file=sys.stderr)


def _jsonable(value):
    try:
        import numpy as np

        if isinstance(value, np.generic):
            return value.item()
        if isinstance(value, np.ndarray):
            return value.tolist()
    except ImportError:
        pass
    return str(value)


def fmt(value, digits=1):
    """Table cell: '-' for missing, fixed digits otherwise."""
    if value is None:
        return "-"
    if isinstance(value, str):
        return value
    if value != value:  # NaN
        return "-"
    return f"{value:.{digits}f}"


def fmt_us(seconds):
    if seconds is None:
        return "-"
    us = seconds * 1e6
    return f"{us:.1f}" if us < 100 else f"{us:.0f}"
