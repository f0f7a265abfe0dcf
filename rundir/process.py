"""Engine processes that stop with their launcher.

An engine (liggghts, mpirun, yade) runs in a process group of its own, so that stopping it
stops everything it started (MPI ranks, YADE's threads and helpers).  rundir.launch turns
SIGTERM and SIGHUP into KeyboardInterrupt; every adapter that waits on an engine process stops
its group on the way out (stop_process_group), so Ctrl-C or Snakemake's cancellation never
leaves a pile running.
"""
import os
import signal
import subprocess

# seconds an engine gets to exit after SIGTERM before SIGKILL
STOP_GRACE_S = 5.0


def start_engine_process(cmd, **popen_kwargs):
    """subprocess.Popen(cmd) as the leader of a new process group."""
    return subprocess.Popen(cmd, start_new_session=True, **popen_kwargs)


def stop_process_group(proc, grace_s=STOP_GRACE_S):
    """SIGTERM to the process group of proc (started by start_engine_process), SIGKILL after
    grace_s if it is still there; a no-op for a process that has exited and been waited for."""
    if proc.poll() is not None:
        return
    for sig, wait_s in ((signal.SIGTERM, grace_s), (signal.SIGKILL, grace_s)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait_s)
            return
        except subprocess.TimeoutExpired:
            continue


def interrupt_on_termination():
    """Make SIGTERM and SIGHUP raise KeyboardInterrupt like SIGINT, so that the finally blocks
    of a run (staging directories removed, engine process groups stopped) run for them too."""
    def raise_interrupt(signum, frame):
        raise KeyboardInterrupt(f"signal {signal.Signals(signum).name}")
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, raise_interrupt)
    # A process started in the background by a non-interactive shell (`nohup bash -c '...' &`)
    # inherits SIGINT ignored, and Python then leaves it ignored: Ctrl-C or Snakemake's SIGINT
    # would let the pile run on.  Restore it.
    signal.signal(signal.SIGINT, signal.default_int_handler)
