"""A pile worker: one process that starts once, imports the engines' Python side and loads our
engine's compiled kernels, then forks one child per pile, each running `rundir.launch` exactly
as its own process would (the same code, the same run directory, the same exit status).

Why: a pile's process spends about 1.6 s of CPU before its first step (Python, numpy, pandas,
numba and its target registries, the cached kernels: README "Time to solution"); a study of 55
piles pays that 55 times, the worker once.  The Snakefile starts one per `snakemake` run on
this machine (config `pile_worker`, default true) and stops it at the end; `rundir.submit` is
the per-pile command, which falls back to running `rundir.launch` itself when no worker answers.

    python -m rundir.worker --socket PATH     # serve until SIGTERM, or until its parent exits

Protocol: the client connects to the UNIX socket at PATH and sends one message, a 4-byte
length and a JSON object {argv, cwd, env}, with its stdout and stderr passed along as file
descriptors (SCM_RIGHTS); the worker forks, the child takes those descriptors, cwd and env and
runs rundir.launch.main(argv); the worker answers with a JSON line {returncode, cpu_s} (the
child's user + system time) when the child has exited.  A client that goes away (killed by
Snakemake) closes its end: the worker then sends the child SIGTERM, which rundir.launch turns
into its usual clean stop (nothing half written).  The worker is single-threaded (a selector
loop), so that forking it is safe.
"""
import argparse
import json
import os
import selectors
import signal
import socket
import struct
import sys

HEADER = struct.Struct("!I")


def read_request(conn):
    """The client's request (dict) and its two file descriptors, or (None, []) on a bad one."""
    msg, fds, _, _ = socket.recv_fds(conn, 1 << 16, 2)
    if len(msg) < HEADER.size or len(fds) != 2:
        for fd in fds:
            os.close(fd)
        return None, []
    try:
        (size,) = HEADER.unpack(msg[:HEADER.size])
        body = msg[HEADER.size:]
        while len(body) < size:
            more = conn.recv(size - len(body))
            if not more:
                break
            body += more
        return json.loads(body), fds
    except (OSError, ValueError):
        for fd in fds:
            os.close(fd)
        raise


def run_child(request, fds):
    """In the forked child: become the pile's own process and run rundir.launch (never returns)."""
    code = 1
    try:
        os.dup2(fds[0], 1)
        os.dup2(fds[1], 2)
        for fd in fds:
            os.close(fd)
        sys.stdout = os.fdopen(1, "w", buffering=1, closefd=False)
        sys.stderr = os.fdopen(2, "w", buffering=1, closefd=False)
        os.setsid()                             # its own group, as a process Snakemake starts
        for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGCHLD):
            signal.signal(sig, signal.SIG_DFL)
        signal.set_wakeup_fd(-1)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        sys.argv = ["rundir.launch", *request["argv"]]
        from rundir.launch import main
        code = main(request["argv"])
    except SystemExit as exc:                   # argparse's usage errors
        code = exc.code if isinstance(exc.code, int) else 2
    except BaseException:
        import traceback
        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)


def prepare():
    """What every pile would load on its own: the launcher, every engine's adapter and what
    its warm_up hook loads (rundir.engines; ours: the serial and the team's compiled kernels,
    the team's threads joined again, so that the worker is single-threaded when it forks)."""
    import importlib
    importlib.import_module("rundir.launch")    # scene, contract, preflight, numpy
    from rundir.engines import warm_up_engines
    warm_up_engines()


def stop_with_parent():
    """Have the kernel send this process SIGTERM when its parent exits (Linux PR_SET_PDEATHSIG),
    so that a snakemake killed outright, even while the worker still warms up, takes the
    worker (and so its piles) with it.  Returns the parent's pid, or None when the parent is
    already gone (this process was orphaned before it could ask)."""
    parent = os.getppid()
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))   # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    return None if parent == 1 or os.getppid() != parent else parent


def serve(sock_path, parent=None):
    parent = parent or os.getppid()
    prepare()
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_w, False)
    signal.set_wakeup_fd(wake_w)
    signal.signal(signal.SIGCHLD, lambda *a: None)
    stop = []
    signal.signal(signal.SIGTERM, lambda *a: stop.append(True))
    signal.signal(signal.SIGINT, lambda *a: stop.append(True))
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    tmp = f"{sock_path}.{os.getpid()}"
    server.bind(tmp)
    server.listen(64)
    os.replace(tmp, sock_path)                  # the socket appears only when it is served
    sel = selectors.DefaultSelector()
    sel.register(server, selectors.EVENT_READ, "accept")
    sel.register(wake_r, selectors.EVENT_READ, "signal")
    children = {}                               # pid -> client connection
    try:
        while not stop and os.getppid() == parent:
            for key, _ in sel.select(timeout=1.0):
                if key.data == "accept":
                    conn, _ = server.accept()
                    conn.settimeout(10.0)       # a client sends its request at once
                    try:
                        request, fds = read_request(conn)
                    except (OSError, ValueError):
                        request, fds = None, []
                    conn.settimeout(None)
                    if request is None:
                        conn.close()
                        continue
                    pid = os.fork()
                    if pid == 0:
                        server.close()
                        run_child(request, fds)
                    for fd in fds:
                        os.close(fd)
                    children[pid] = conn
                    sel.register(conn, selectors.EVENT_READ, pid)
                elif key.data == "signal":
                    os.read(wake_r, 512)
                else:                           # the client went away: stop its pile
                    try:
                        gone = not key.fileobj.recv(1)
                    except OSError:
                        gone = True
                    if gone:
                        sel.unregister(key.fileobj)
                        try:
                            os.kill(key.data, signal.SIGTERM)
                        except ProcessLookupError:
                            pass
            reap(children, sel)
    finally:
        for pid in children:
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for pid in list(children):
            os.waitpid(pid, 0)
        server.close()
        try:
            os.unlink(sock_path)
        except FileNotFoundError:
            pass


def reap(children, sel):
    """Answer the clients of the children that have exited."""
    while children:
        pid, status, usage = os.wait4(-1, os.WNOHANG)
        if pid == 0:
            return
        conn = children.pop(pid, None)
        if conn is None:
            continue
        code = os.waitstatus_to_exitcode(status)
        reply = {"returncode": code if code >= 0 else 128 - code,
                 "cpu_s": usage.ru_utime + usage.ru_stime}
        try:
            sel.unregister(conn)
        except (KeyError, ValueError):
            pass
        try:
            conn.sendall((json.dumps(reply) + "\n").encode())
        except OSError:
            pass
        conn.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description="Serve piles to rundir.submit from one process.")
    ap.add_argument("--socket", required=True, help="path of the UNIX socket to serve")
    args = ap.parse_args(argv)
    parent = stop_with_parent()
    if parent is None:
        return 0
    serve(args.socket, parent)
    return 0


if __name__ == "__main__":
    sys.exit(main())
