"""Run one pile through the pile worker when one serves this run, else as its own process.

    python -m rundir.submit ARGS...     # ARGS exactly those of python -m rundir.launch

With STRESSDIP_WORKER naming the socket of a running `rundir.worker` (the Snakefile sets it),
the pile runs in a child forked from that worker, with this process's stdout, stderr, working
directory and environment, and this process exits with the pile's status; the worker's
answer (the child's CPU time) goes to stderr as one line.  Without a worker (none started, or
none answering, e.g. on a cluster node), this process becomes `python -m rundir.launch ARGS`.
Only the standard library is imported here: this process's own start-up is about 30 ms.
Killing this process (Snakemake cancelling the job) stops the pile: the worker sees the
connection close and sends the child SIGTERM.
"""
import json
import os
import signal
import socket
import sys

from rundir.worker import HEADER


def connect(path):
    """A connected socket to the worker at path, or None."""
    if not path:
        return None
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        s.connect(path)
    except OSError:
        s.close()
        return None
    return s


def run_in_process(argv):
    os.execv(sys.executable, [sys.executable, "-m", "rundir.launch", *argv])


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    s = connect(os.environ.get("STRESSDIP_WORKER"))
    if s is None:
        run_in_process(argv)
    body = json.dumps({"argv": argv, "cwd": os.getcwd(), "env": dict(os.environ)}).encode()
    sys.stdout.flush()
    sys.stderr.flush()
    socket.send_fds(s, [HEADER.pack(len(body)) + body], [1, 2])
    # SIGTERM / SIGHUP / SIGINT: close the connection, which stops the pile, and exit as killed
    def stop(signum, frame):
        s.close()
        os._exit(128 + signum)
    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        signal.signal(sig, stop)
    reply = b""
    while not reply.endswith(b"\n"):
        more = s.recv(4096)
        if not more:
            print("error: the pile worker went away before the pile ended", file=sys.stderr)
            return 1
        reply += more
    answer = json.loads(reply)
    print(f"[worker] the pile's process: {answer['cpu_s']:.2f} s of CPU", file=sys.stderr)
    return int(answer["returncode"])


if __name__ == "__main__":
    sys.exit(main())
