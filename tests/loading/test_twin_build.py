"""The twin compiler's containment of numba.pycc: only pycc's pending-deprecation notice is
silenced, and a missing pycc or setuptools is one line naming the compile extra."""
from __future__ import annotations

import os

from tests.helpers import GENERATED, ROOT, assert_one_line_error, run_cli, run_python


def test_only_the_pycc_notice_is_silenced():
    proc = run_python("import warnings; warnings.simplefilter('always'); from ikgen.twin_build import pycc; "
                      "pycc(); warnings.warn('another notice', PendingDeprecationWarning)")
    assert proc.returncode == 0, proc.stderr
    assert "pycc" not in proc.stderr and "another notice" in proc.stderr
    bare = run_python("import warnings; warnings.simplefilter('always'); from numba.pycc import CC")
    assert "'pycc' module is pending deprecation" in bare.stderr  # what the filter matches


def test_compile_without_setuptools_names_the_compile_extra(tmp_path):
    fake = tmp_path / "site" / "setuptools"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('No module named setuptools')\n")
    env = {"PYTHONPATH": str(tmp_path / "site") + os.pathsep + str(ROOT), "IKGEN_CACHE_DIR": str(tmp_path / "cache")}
    proc = run_cli("compile", GENERATED / "planar2r.py", env=env)
    assert_one_line_error(proc, contains=["pip install 'ikgen[compile]'"])
    assert not (tmp_path / "cache" / "compiled").exists() or not any((tmp_path / "cache" / "compiled").iterdir())
