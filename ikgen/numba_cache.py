"""numba's on-disk cache of generated modules, kept apart per module name.

numba keys a cached function's files by the source file (``__pycache__/<stem>.<function>-<line>``)
but pickles into them the name of the module that compiled it, and imports that module by name
when it loads them. One file is imported under several names (``from generated import ur5`` is
``generated.ur5``; ``ikgen.load`` of the same file from another folder, or running it as
``__main__``, gives another name), so cache files written under one name fail to load under the
other (``ModuleNotFoundError`` from numba's cache loader). Here numba's own choice of cache folder
is kept and the module's name goes into the file names: each name reads only what it wrote.

Only generated modules that registered their file (``register``, run by every generated module as
it is imported, before its functions are decorated) are affected; numba's other caching is not.
"""
from __future__ import annotations

import hashlib
import os

from numba.core import caching

_CacheLocator = caching._CacheLocator
_CacheImpl = getattr(caching, "CacheImpl", None) or caching._CacheImpl  # the name before numba 0.61

_files: set[str] = set()


def register(path) -> None:
    """Give the cached functions of the generated module at ``path`` cache files of their own per
    module name (call before the module's functions are decorated)."""
    if NameKeyedLocator not in _CacheImpl._locator_classes:
        _CacheImpl._locator_classes.insert(0, NameKeyedLocator)
    _files.add(os.path.abspath(path))


def name_tag(module_name: str) -> str:
    """The part of a cache file's name that stands for the module name."""
    return hashlib.sha256(module_name.encode()).hexdigest()[:12]


class NameKeyedLocator(_CacheLocator):
    """The locator numba would pick for the function, with the module name in the disambiguator
    (which numba puts into the cache file names)."""

    def __init__(self, inner, tag):
        self._inner = inner
        self._tag = tag
        self._py_file = getattr(inner, "_py_file", None)  # numba's warnings read it

    def ensure_cache_path(self):
        self._inner.ensure_cache_path()

    def get_cache_path(self):
        return self._inner.get_cache_path()

    def get_source_stamp(self):
        return self._inner.get_source_stamp()

    def get_disambiguator(self):
        return f"{self._inner.get_disambiguator()}-{self._tag}"

    @classmethod
    def from_function(cls, py_func, py_file):
        name = py_func.__globals__.get("__name__")
        if not isinstance(name, str) or os.path.abspath(py_file) not in _files:
            return None
        for other in _CacheImpl._locator_classes:
            if other is not cls:
                inner = other.from_function(py_func, py_file)
                if inner is not None:
                    return cls(inner, name_tag(name))
        return None
