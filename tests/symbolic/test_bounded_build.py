"""Every accepted robot file builds in bounded time; adversarial ones are refused in one line.

Each case is either refused with a one-line DescriptionError (at read time or by the symbolic
layer's checks) or rendered by ``ikgen.api.render`` within BOUND seconds in a fresh process,
so a build that hangs fails the test instead of the session. The bound is generous: the target
is a minute for any accepted file of at most 64 KB on a loaded two-core machine.
"""
from __future__ import annotations

import random
import subprocess
import sys

import pytest

import ikgen
from ikgen import api
from ikgen.errors import DescriptionError
from tests.helpers import cli_env

BOUND = 60  # seconds for one build of an accepted file


def _render_in_child(path, tmp_path):
    """Render ``path`` in a fresh process killed after BOUND s -> (seconds, error line or '')."""
    script = ("import sys, time\nfrom ikgen import api\nfrom ikgen.errors import DescriptionError\n"
              "t = time.perf_counter()\ntry:\n    api.render(sys.argv[1])\nexcept DescriptionError as exc:\n"
              "    print('refused', exc)\nelse:\n    print('built', time.perf_counter() - t)\n")
    proc = subprocess.run([sys.executable, "-c", script, str(path)], cwd=tmp_path, env=cli_env(),
                          capture_output=True, text=True, timeout=BOUND + 30)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _fk_file(entries, joints=("a", "b"), parameters=""):
    fk = "\n".join(f'  x{i}: "{e}"' for i, e in enumerate(entries))
    return f"name: arm\njoints: [{', '.join(joints)}]\n{parameters}fk:\n{fk}\n"


# -- refused at read time ------------------------------------------------------------------------
REFUSED = {
    "product_of_13": (_fk_file(["*".join(["a"] * 13)]), "a product of 13 factors"),
    "exp_tower_4": (_fk_file(["exp(exp(exp(exp(a))))"]), "exp/log calls nested 4 deep"),
    "log_exp_tower_4": (_fk_file(["log(exp(log(exp(a + 2))))"]), "exp/log calls nested 4 deep"),
    "dh_15_joints": ("name: arm\nconvention: standard\njoints:\n" + "".join(
        f"  - {{name: j{i}, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}}\n" for i in range(15)),
        "15 joints; a DH chain of at most 14 is supported"),
}


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_refused_at_read_time(name, tmp_path):
    text, part = REFUSED[name]
    with pytest.raises(DescriptionError) as info:
        ikgen.read_spec(_write(tmp_path, f"{name}.yaml", text))
    assert part in str(info.value) and "\n" not in str(info.value)


# -- refused by the symbolic layer, before any code is written -----------------------------------
NONFINITE = {
    # each factor is finite, but sympy folds L*a*L into 1e384*a: a float64 kernel computes inf
    "folded_product": (_fk_file(["L*a*L"], parameters='parameters: {L: "1e12**16"}\n'),
                       "fk.x0: holds the constant 1.00e+384, beyond +-1e+100"),
    "folded_quotient": (_fk_file(["a/1e-300/1e-300"]), "fk.x0: holds the constant 1.00e+600"),
    "literal_product": (_fk_file(["*".join(["1e12"] * 5 + ["a**2"] + ["1e12"] * 4)]),
                        "fk.x0: holds the constant 1.00e+108"),
}


@pytest.mark.parametrize("name", sorted(NONFINITE))
def test_constants_too_large_for_float64_are_refused(name, tmp_path):
    text, part = NONFINITE[name]
    path = _write(tmp_path, f"{name}.yaml", text)
    ikgen.read_spec(path)   # each part is a valid expression
    with pytest.raises(DescriptionError) as info:
        api.render(path)
    assert part in str(info.value) and "\n" not in str(info.value), str(info.value)


# -- built in bounded time -----------------------------------------------------------------------
def _dh(n):
    return "name: arm\nconvention: standard\njoints:\n" + "".join(
        f"  - {{name: j{i}, a: {0.1 + 0.01 * i}, alpha: {0.3 + 0.01 * i}, d: {0.05 + 0.002 * i}, theta: 0.1, "
        "limits: [-3, 3]}\n" for i in range(n))


def _urdf(n):
    links = "".join(f'<link name="l{i}"/>\n' for i in range(n + 1))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0.1 0.02 {round(0.03 * i, 4)}" rpy="0.1 {round(0.2 + 0.01 * i, 4)} 0.3"/>'
        f'<axis xyz="0.{i + 1} 0.3 0.9"/><limit lower="-3" upper="3"/></joint>\n' for i in range(n))
    return f'<robot name="r{n}">\n{links}{joints}</robot>\n'


def _wide_fk():
    """64 joints, 64 task coordinates of near 400 parts each: 12-factor products of all joints."""
    joints = [f"j{i}" for i in range(64)]
    rng = random.Random(5)

    def entry():
        return " + ".join("*".join(f"sin({j})" for j in rng.sample(joints, k)) for k in (12, 12, 12, 12, 8))
    return _fk_file([entry() for _ in range(64)], joints=joints)


FAST = {
    # sympy folds these into (.)**48; turn_periodic's expansion of the shifted difference is bounded
    "folded_power_48": ("x.yaml", _fk_file(["(a + b + L)**16*(a + b + L)**16*(a + b + L)**16"],
                                           parameters="parameters: {L: 1.5}\n")),
    "expands_to_zero": ("x.yaml", _fk_file(["(a + b)**2 - a**2 - 2*a*b - b**2 + sin(a)"] * 8)),
    "exp_tower_3": ("x.yaml", _fk_file(["exp(exp(exp(a)))"])),
    "product_of_12": ("x.yaml", _fk_file(["*".join(["cos(a)", "sin(b)"] * 6)])),
}
SLOW = {
    "dh_14_joints": ("x.yaml", _dh(14)),
    "urdf_14_general_joints": ("x.urdf", _urdf(14)),
    "fk_64_by_64": ("x.yaml", _wide_fk()),
}


@pytest.mark.parametrize("name", sorted(FAST))
def test_adversarial_but_valid_files_build_quickly(name, tmp_path):
    filename, text = FAST[name]
    out = _render_in_child(_write(tmp_path, filename, text), tmp_path)
    assert out.startswith("built"), out


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SLOW))
def test_largest_accepted_robots_build_within_the_bound(name, tmp_path):
    filename, text = SLOW[name]
    assert len(text.encode()) <= 64_000
    out = _render_in_child(_write(tmp_path, filename, text), tmp_path)
    assert out.startswith("built") and float(out.split()[1]) < BOUND, out


def test_expansion_estimate_bounds_what_expand_produces():
    import sympy as sp

    from ikgen.symbolic.checks import expanded_terms

    a, b, c = sp.symbols("a b c")
    for expr in [(a + b + c) ** 16, (a + b + 1) ** 7 * (a - c), sp.sin((a + b) ** 3) * (a + c), (a + b) ** -2 + c]:
        assert expanded_terms(expr) >= len(sp.Add.make_args(sp.expand(expr)))
    assert expanded_terms((a + b + c + 2 * sp.pi) ** 48) > 2000
