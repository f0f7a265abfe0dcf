"""The clock this machine's cores actually run at, measured, and what /proc/cpuinfo says.

    .venv/bin/python -m bench.cpu_clock            # prints; writes results/bench/cpu_clock.csv

A chain of dependent register-register integer adds (inline assembly, so no compiler can fold
it) retires one add per cycle on every x86 core of the last 20 years: adds per second of CPU
time = the clock the core runs at under load (turbo or boost included), which is what converts
the benches' nanoseconds into cycles.  /proc/cpuinfo's "cpu MHz" is often the nominal clock of a virtual machine's host, not
that.  Needs gcc and an x86-64 CPU.  A measurement, not a test; take the median of --repeat.
"""
import argparse
import ctypes
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import write_table                               # noqa: E402

ADDS_PER_ITERATION = 16
C_SOURCE = r"""
#include <stdint.h>
/* n iterations of 16 dependent register-register adds (x += one, with one in a register: an
   add of an immediate can be folded by the renamer of recent Intel cores, Golden Cove and
   later, which then retire such a chain at several adds per cycle) */
int64_t add_chain(int64_t n) {
    int64_t x = 0, one = 1;
    for (int64_t i = 0; i < n; ++i) {
        __asm__ volatile(
            "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
            "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
            "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
            "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0"
            : "+r"(x) : "r"(one));
    }
    return x;
}
"""
COLUMNS = ["cpu_model", "cpuinfo_mhz", "n_cpus", "measured_ghz", "measured_ghz_min",
           "measured_ghz_max", "repeat", "note"]


def cpuinfo():
    """(model name, first 'cpu MHz' value, number of processors) from /proc/cpuinfo."""
    model, mhz, n = platform.processor() or "unknown", None, 0
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            key, value = key.strip(), value.strip()
            if key == "model name":
                model, n = value, n + 1
            elif key == "cpu MHz" and mhz is None:
                mhz = float(value)
    except OSError:
        pass
    return model, mhz, n


def build(work):
    gcc = shutil.which("gcc")
    if gcc is None:
        raise SystemExit("bench.cpu_clock needs gcc (apt-get install gcc)")
    src, lib = Path(work) / "chain.c", Path(work) / "chain.so"
    src.write_text(C_SOURCE)
    subprocess.run([gcc, "-O2", "-shared", "-fPIC", str(src), "-o", str(lib)], check=True)
    fn = ctypes.CDLL(str(lib)).add_chain
    fn.restype, fn.argtypes = ctypes.c_int64, [ctypes.c_int64]
    return fn


def measured_ghz(fn, iterations):
    """Adds per second of CPU time of this thread (not wall time: on a shared machine the
    thread is descheduled at times, and those gaps are not cycles of the core)."""
    t0 = time.thread_time()
    assert fn(iterations) == ADDS_PER_ITERATION * iterations
    return ADDS_PER_ITERATION * iterations / (time.thread_time() - t0) / 1e9


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=50_000_000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--out", default=str(ROOT / "results/bench/cpu_clock.csv"))
    args = ap.parse_args(argv)
    if platform.machine() not in ("x86_64", "AMD64"):
        raise SystemExit(f"bench.cpu_clock needs an x86-64 CPU, this is {platform.machine()}")
    model, mhz, n = cpuinfo()
    with tempfile.TemporaryDirectory(prefix="stressdip-clock-") as work:
        fn = build(work)
        measured_ghz(fn, args.iterations // 10)               # warm up the core's clock
        ghz = sorted(measured_ghz(fn, args.iterations) for _ in range(args.repeat))
    row = {"cpu_model": model, "cpuinfo_mhz": mhz, "n_cpus": n, "measured_ghz": ghz[len(ghz) // 2],
           "measured_ghz_min": ghz[0], "measured_ghz_max": ghz[-1], "repeat": args.repeat,
           "note": f"median of {args.repeat} chains of {ADDS_PER_ITERATION * args.iterations:.3g}"
                   f" dependent adds"}
    print(f"{model}: /proc/cpuinfo {mhz} MHz, {n} CPUs; dependent adds: "
          f"{row['measured_ghz']:.2f} GHz ({ghz[0]:.2f}-{ghz[-1]:.2f})")
    print(f"written {write_table(args.out, COLUMNS, [row])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
