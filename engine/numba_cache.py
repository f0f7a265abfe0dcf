"""Loading the kernels' machine code from numba's cache without loading numba's compiler.

numba's Cache.load_overload first refreshes the target context: it imports and installs every
implementation registry numba has (numpy, random, typed containers, jitclass, ...), the
registries a *compile* needs to type and lower code.  Machine code loaded from the cache needs
none of them, only the runtime (NRT) it calls into; the refresh, and the import of numba's
NumPy implementations before it, cost 30-60 ms of CPU of a fresh smoke pile (its kernels' first
calls timed with and without, in fresh processes).  lean_cache_loads() makes a
cache hit initialize the runtime alone; a miss still compiles as before, and the compiler
refreshes the context itself (numba.core.compiler.CompilerBase), after
import_numba_np_without_blas_probe.  The machine code run is the same either way: this changes
what is imported, not what is loaded.
"""
import importlib
import importlib.abc
import sys

from numba.core import caching
from numba.core.runtime import rtsys


class _RefuseScipyLinalg(importlib.abc.MetaPathFinder):
    """An import finder that refuses scipy.linalg (see import_numba_np_without_blas_probe)."""

    def find_spec(self, name, path=None, target=None):
        if name == "scipy.linalg":
            raise ImportError("scipy.linalg is not loaded for numba's BLAS probe")
        return None


def import_numba_np_without_blas_probe():
    """Import numba's NumPy implementations (which numba's compiler loads first) with their BLAS
    probe failing fast: the probe imports scipy.linalg, 0.2-0.3 s of CPU (measured), and its
    one use there is np.correlate's inner product, which no kernel calls.  Nothing changes
    where scipy.linalg is loaded already."""
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return
    finder = _RefuseScipyLinalg()
    sys.meta_path.insert(0, finder)
    try:
        importlib.import_module("numba.np.arraymath")
    finally:
        sys.meta_path.remove(finder)


def _load_overload_lean(self, sig, target_context):
    """numba.core.caching.Cache.load_overload without target_context.refresh(); a miss (numba
    compiles next, and refreshes) first imports numba's NumPy implementations without the
    BLAS probe."""
    rtsys.initialize(target_context)
    with self._guard_against_spurious_io_errors():
        cres = self._load_overload(sig, target_context)
    if cres is None:
        import_numba_np_without_blas_probe()
    return cres


def lean_cache_loads():
    """Install _load_overload_lean as numba's cache load, once; True when it is installed.  A
    numba whose cache lacks the two methods it calls keeps its own load (nothing breaks, the
    start-up is only slower)."""
    cache = caching.Cache
    if cache.load_overload is _load_overload_lean:
        return True
    if not all(hasattr(cache, m) for m in ("_guard_against_spurious_io_errors",
                                           "_load_overload")):
        import_numba_np_without_blas_probe()
        return False
    cache.load_overload = _load_overload_lean
    return True
