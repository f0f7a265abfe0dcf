"""Loading the kernels' machine code from numba's cache without loading numba's compiler.

numba's Cache.load_overload first refreshes the target context: it imports and installs every
implementation registry numba has (numpy, random, typed containers, jitclass, ...), the
registries a *compile* needs to type and lower code.  Machine code loaded from the cache needs
none of them, only the runtime (NRT) it calls into; the refresh was about a fifth of a fresh
smoke pile's start-up CPU (python -m bench.startup --breakdown).  lean_cache_loads() makes a
cache hit initialize the runtime alone; a miss still compiles as before, and the compiler
refreshes the context itself (numba.core.compiler.CompilerBase).  The machine code run is the
same either way: this changes what is imported, not what is loaded.
"""
from numba.core import caching
from numba.core.runtime import rtsys


def _load_overload_lean(self, sig, target_context):
    """numba.core.caching.Cache.load_overload without target_context.refresh()."""
    rtsys.initialize(target_context)
    with self._guard_against_spurious_io_errors():
        return self._load_overload(sig, target_context)


def lean_cache_loads():
    """Install _load_overload_lean as numba's cache load, once; True when it is installed.  A
    numba whose cache lacks the two methods it calls keeps its own load (nothing breaks, the
    start-up is only slower)."""
    cache = caching.Cache
    if cache.load_overload is _load_overload_lean:
        return True
    if not all(hasattr(cache, m) for m in ("_guard_against_spurious_io_errors",
                                           "_load_overload")):
        return False
    cache.load_overload = _load_overload_lean
    return True
