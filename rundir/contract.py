"""The run-directory contract: what every engine (ours, LIGGGHTS, YADE, a user's own) writes.

A run directory holds

    run.json              provenance and status (RUN_JSON_FIELDS)
    scene.yaml            the resolved scene the run used
    base_contacts.csv     one row per particle-base contact at the final state (BASE_CONTACT_COLUMNS)
    particles.csv         final particle states (PARTICLE_COLUMNS)
    pair_contacts.csv     optional: particle-particle contacts at the final state (PAIR_CONTACT_COLUMNS)
    timeseries.csv        optional: kinetic energy and particle counts in time (TIMESERIES_COLUMNS)
    clump_members.csv     clump grains only: the member discs at the final state (CLUMP_MEMBER_COLUMNS)
    snapshots/NNNNN.csv   optional: particle states at output instants (SNAPSHOT_COLUMNS), with
                          snapshots/index.csv (snapshot, t_s)
    snapshots/NNNNN.vt*   optional: the same snapshots as the engine's own VTK output, for
                          ParaView (XML unstructured grid .vtu): points with
                          radius, velocity, force and contact count
    <engine files>        optional: engine-specific files kept verbatim (e.g. yade.log), passed
                          as write_run(..., extra_files={name: source path})

All quantities SI, units in the column names.  Coordinates: x along the base (0 under the funnel
outlet), z up from the base surface, y out of plane; omega_y_rad_s is the y component of the
angular velocity in the right-handed (x, y, z) frame.  Forces in base_contacts.csv are those the
particle exerts on the base: fn_N > 0 pushes the base down, ft_N is the x component.

A run is written into a sibling temporary directory and renamed into place when complete, so a
reader never sees half a run.  run.json records every other file of the run (snapshots
included): its size in bytes, sha256 and, for a table, its row count (RUN_JSON_FIELDS "files"),
and the sha256 of its own other fields ("record_sha256"); read_run and read_snapshots check each
file they read against the record and refuse a missing, truncated or altered one with a
RunFileError, whose message is one line naming the file and what is wrong (verify_run checks
every file; python -m rundir.verify RUN...).  A run directory written without the record still
reads, with one UnrecordedRunWarning.  A write that finds no room (ENOSPC) leaves nothing in
place and keeps the pile's final state in a file elsewhere (rundir.salvage), named in the error.
A failed run still gets a run directory whose run.json has status "failed" and the reason (and
any diagnostics); readers refuse it.  A failure never
replaces a finished run (write_failed_run then writes <name>.failed beside it), and the command
line (rundir.launch) records every failure in <out>.failed, out of Snakemake's reach.
"""
import errno
import hashlib
import io
import json
import os
import shutil
import subprocess
import warnings
from pathlib import Path

import numpy as np
import yaml

CONTRACT_VERSION = 1

BASE_CONTACT_COLUMNS = {
    "particle_id": "particle id (1-based, as in particles.csv)",
    "x_m": "contact point position along the base [m]",
    "fn_N": "normal force of the particle on the base, positive pushing down [N]",
    "ft_N": "tangential (x) force of the particle on the base [N]",
    "radius_m": "particle radius [m]",
}

PARTICLE_COLUMNS = {
    "id": "particle id (1-based)",
    "x_m": "centre x [m]",
    "z_m": "centre z [m]",
    "radius_m": "radius [m]",
    "mass_kg": "mass [kg]",
    "vx_m_s": "velocity x [m/s]",
    "vz_m_s": "velocity z [m/s]",
    "omega_y_rad_s": "angular velocity about y [rad/s]",
}

PAIR_CONTACT_COLUMNS = {
    "id_i": "particle id i",
    "id_j": "particle id j",
    "x_m": "contact point x [m]",
    "z_m": "contact point z [m]",
    "fn_N": "normal force magnitude, positive in compression [N]",
    "ft_N": "tangential force magnitude [N]",
    "fx_N": "x component of the contact force on particle id_i (by id_j) [N]",
    "fz_N": "z component of the contact force on particle id_i (by id_j) [N]",
}

TIMESERIES_COLUMNS = {
    "t_s": "simulated time [s]",
    "kinetic_energy_J": "total translational plus rotational kinetic energy [J]",
    "n_in_funnel": "particles above the funnel outlet and between its plates",
    "n_lost": "particles that left the domain (fell off the base)",
}

SNAPSHOT_COLUMNS = {k: PARTICLE_COLUMNS[k] for k in
                    ("id", "x_m", "z_m", "radius_m", "vx_m_s", "vz_m_s", "omega_y_rad_s")}

# Clump grains (scene particles.shape kind clump): particles.csv and the snapshots hold one row
# per grain (x_m, z_m its centre of mass, radius_m its circumscribed radius) and add this
# column; base and pair contacts hold one row per member disc in contact (particle ids, id_i,
# id_j: the grains'; base radius_m: the member's); clump_members.csv lists the member discs.
CLUMP_PARTICLE_COLUMNS = {
    "theta_rad": "orientation of the grain: its member layout turned by theta about y [rad]",
}

CLUMP_MEMBER_COLUMNS = {
    "particle_id": "grain id (as in particles.csv)",
    "member": "member number within its grain (0-based, the order of the scene's members)",
    "x_m": "member disc centre x [m]",
    "z_m": "member disc centre z [m]",
    "radius_m": "member disc radius [m]",
}

RUN_JSON_FIELDS = {
    "contract_version": "integer version of this contract",
    "engine": "{name, version}",
    "status": "ok | failed",
    "reason": "why a run failed (null when ok)",
    "diagnostics": "engine-specific failure details, e.g. {step, particle_ids}",
    "scene_name": "scene name",
    "scene_sha256": "sha256 of the resolved scene (scene.load.scene_hash)",
    "seed": "seed of the initial particles",
    "dt_s": "timestep [s]",
    "steps": "timesteps run",
    "simulated_time_s": "simulated time [s]",
    "wall_time_s": "wall-clock time of the engine run [s]",
    "n_particles": "particles in the scene",
    "n_lost": "particles that left the domain",
    "ns_per_particle_step": "wall_time_s * 1e9 / (steps * n_particles)",
    "deck_sha256": "sha256 of the rendered deck for deck-driven engines, else null",
    "deck_edited": "true when the deck that ran is not the one the scene renders (its own deck, "
                   "a hand edit, a command-line override): the scene alone does not describe "
                   "the run; null for engines without a deck",
    "deck": "for deck-driven engines: {source, sha256, rendered_sha256, scene_deck_sha256, "
            "files_edited, var_overrides, vars_edited}, else null",
    "git_revision": "this project's git revision (with -dirty when modified)",
    "created_utc": "ISO time the run finished",
    "files": "{path in the run directory: {bytes, sha256, rows (tables: data rows)}} of every "
             "other file of the run, snapshots included; readers check it",
    "record_sha256": "sha256 of run.json's other fields (canonical JSON: sorted keys, no "
                     "spaces); readers check it",
}

# The files of a run that are tables with a header line (their record has rows).
TABLE_SUFFIX = ".csv"


class EngineFailure(RuntimeError):
    """An engine run that did not produce a valid pile; carries what run.json should record."""

    def __init__(self, reason, diagnostics=None, run_info=None):
        super().__init__(reason)
        self.reason = reason
        self.diagnostics = diagnostics
        self.run_info = run_info or {}


class RunDirError(RuntimeError):
    """A run directory that breaks the contract or records a failed run (a one-line message)."""


class RunFileError(RunDirError):
    """A file of a run directory that is missing, cut short, altered or unreadable.  Its
    message is one line: the file's path and what is wrong with it."""

    def __init__(self, path, problem):
        self.path, self.problem = Path(path), one_line(problem)
        super().__init__(f"{path}: {self.problem}")


class NoRoomError(RunDirError):
    """A run that could not be written for want of room on disk; nothing of it was left in
    place, and salvage (when not None) is the file that keeps the pile's final state."""

    def __init__(self, message, salvage=None):
        super().__init__(one_line(message))
        self.salvage = salvage


class UnrecordedRunWarning(UserWarning):
    """A run directory whose run.json has no record of its files: read, but unchecked."""


def one_line(text):
    """text with every run of white space (newlines included) made one space."""
    return " ".join(str(text).split())


NO_ROOM_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)


def git_revision():
    root = Path(__file__).resolve().parent.parent
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, check=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return None


def _check_columns(df, columns, what):
    missing = [c for c in columns if c not in table_columns(df)]
    if missing:
        raise RunDirError(f"{what} lacks columns {missing}")


def staging_dir(final_dir):
    """A fresh temporary sibling of final_dir to write a run into.  The staging directories of
    writers that died before they finished (SIGKILL, a power cut) are removed here."""
    final_dir = Path(final_dir)
    tmp = final_dir.parent / f".{final_dir.name}.partial-{os.getpid()}"
    if tmp.exists():
        shutil.rmtree(tmp)
    remove_stale_staging(final_dir)
    tmp.mkdir(parents=True)
    return tmp


def remove_stale_staging(final_dir):
    """Remove the staging directories of final_dir whose writer process is gone."""
    final_dir = Path(final_dir)
    if not final_dir.parent.is_dir():
        return
    for old in final_dir.parent.glob(f".{final_dir.name}.partial-*"):
        pid = old.name.rsplit("-", 1)[1]
        if pid.isdigit() and not process_alive(int(pid)):
            shutil.rmtree(old, ignore_errors=True)


def process_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def commit_dir(tmp_dir, final_dir):
    """Atomically replace final_dir by the finished tmp_dir."""
    final_dir = Path(final_dir)
    if final_dir.exists():
        shutil.rmtree(final_dir)
    os.replace(tmp_dir, final_dir)


def table_columns(df):
    """The column names of a table: a DataFrame, or a dict of column name -> 1-D array (what
    an engine may hand over for a snapshot: a pile writes them by the hundred, and building a
    DataFrame for each cost more than writing it)."""
    return list(df.keys()) if isinstance(df, dict) else list(df.columns)


def table_rows(df):
    """The row count of a table (a DataFrame or a dict of columns)."""
    return len(next(iter(df.values()), ())) if isinstance(df, dict) else len(df)


def in_columns(df, columns):
    """df with exactly these columns in this order (itself when it has them already)."""
    columns = list(columns)
    if table_columns(df) == columns:
        return df
    return {c: df[c] for c in columns} if isinstance(df, dict) else df[columns]


def write_csv(df, path):
    """df.to_csv(path, index=False), twice as fast for a table of plain numbers (the 90
    snapshots of a 1000-grain pile: 0.65 s less): Python's shortest repr of each float, as
    pandas writes it.  A table with text, NaN or None goes through pandas (it writes those
    its own way: quoting, empty fields).  df: a DataFrame or a dict of columns
    (table_columns)."""
    if isinstance(df, dict):
        df = {c: np.asarray(a) for c, a in df.items()}
        arrays = list(df.values())
    else:
        arrays = [df[c].to_numpy() for c in df.columns]
    plain = (all(a.dtype.kind in "iubf" for a in arrays)
             and not any(a.dtype.kind == "f" and np.isnan(a).any() for a in arrays))
    if not plain:
        import pandas as pd     # only here: a pile's own tables are plain numbers
        pd.DataFrame(df).to_csv(path, index=False)
        return
    columns = [a.tolist() for a in arrays]
    with open(path, "w") as f:
        f.write(",".join(map(str, table_columns(df))) + "\n")
        f.writelines(",".join(map(str, row)) + "\n" for row in zip(*columns))


def with_clump_columns(df, columns):
    """columns, and the clump columns (CLUMP_PARTICLE_COLUMNS) that df has."""
    return list(columns) + [c for c in CLUMP_PARTICLE_COLUMNS if c in table_columns(df)]


def write_run(out_dir, run_info, scene, particles, base_contacts, timeseries=None,
              snapshots=None, pair_contacts=None, extra_files=None, snapshot_files=None,
              clump_members=None):
    """Write a complete run directory atomically.

    run_info: dict with at least engine, status, seed, dt_s, steps, simulated_time_s,
    wall_time_s; the rest of RUN_JSON_FIELDS is filled here.  particles, base_contacts,
    timeseries, pair_contacts: tables with the contract's columns, each a DataFrame or a dict of
    columns (table_columns; pandas is then not loaded for plain numbers).  snapshots: list of
    (t_s, table).
    extra_files: {file name in the run directory: existing source path}, copied verbatim (engine
    logs and the like); a name may not shadow a contract file.  snapshot_files: the same for
    snapshots/ (the engine's VTK files of the snapshots).  clump_members: the member discs of
    clump grains (CLUMP_MEMBER_COLUMNS), whose particles and snapshots add theta_rad.
    With no room on disk (ENOSPC, EDQUOT, EFBIG) nothing is left in place and NoRoomError says,
    in one line, where the pile's final state was kept (rundir.salvage writes it again).
    """

    _check_columns(particles, PARTICLE_COLUMNS, "particles table")
    _check_columns(base_contacts, BASE_CONTACT_COLUMNS, "base contacts table")
    tmp = None
    try:
        tmp = staging_dir(out_dir)
        (tmp / "scene.yaml").write_text(yaml.safe_dump(scene, sort_keys=False))
        write_csv(in_columns(particles, with_clump_columns(particles, PARTICLE_COLUMNS)),
                  tmp / "particles.csv")
        write_csv(in_columns(base_contacts, BASE_CONTACT_COLUMNS), tmp / "base_contacts.csv")
        if timeseries is not None:
            _check_columns(timeseries, TIMESERIES_COLUMNS, "time series")
            write_csv(in_columns(timeseries, TIMESERIES_COLUMNS), tmp / "timeseries.csv")
        if pair_contacts is not None:
            _check_columns(pair_contacts, PAIR_CONTACT_COLUMNS, "pair contacts table")
            write_csv(in_columns(pair_contacts, PAIR_CONTACT_COLUMNS), tmp / "pair_contacts.csv")
        if clump_members is not None:
            _check_columns(clump_members, CLUMP_MEMBER_COLUMNS, "clump members table")
            write_csv(in_columns(clump_members, CLUMP_MEMBER_COLUMNS), tmp / "clump_members.csv")
        if snapshots:
            snap_dir = tmp / "snapshots"
            snap_dir.mkdir()
            times = []
            for k, (t, df) in enumerate(snapshots):
                _check_columns(df, SNAPSHOT_COLUMNS, "snapshot")
                write_csv(in_columns(df, with_clump_columns(df, SNAPSHOT_COLUMNS)),
                          snap_dir / f"{k:05d}.csv")
                times.append(t)
            write_csv({"snapshot": np.arange(len(times)), "t_s": np.asarray(times)},
                      snap_dir / "index.csv")
        for folder, files in ((tmp, extra_files), (tmp / "snapshots", snapshot_files)):
            for name, source in (files or {}).items():
                if Path(name).name != name or name == "run.json" or (folder / name).exists():
                    raise RunDirError(f"extra file name '{name}' is not a plain new file name")
                folder.mkdir(exist_ok=True)
                shutil.copyfile(source, folder / name)
        info = complete_run_info(run_info, scene, n_particles=table_rows(particles))
        write_run_json(tmp, info)
        commit_dir(tmp, out_dir)
    except OSError as exc:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        if exc.errno not in NO_ROOM_ERRNOS:
            raise
        state = dict(run_info=run_info, scene=scene, particles=particles,
                     base_contacts=base_contacts, timeseries=timeseries, snapshots=snapshots,
                     pair_contacts=pair_contacts, extra_files=extra_files,
                     snapshot_files=snapshot_files, clump_members=clump_members)
        raise no_room_error(out_dir, exc, state) from None
    except BaseException:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        raise
    return Path(out_dir)


def no_room_error(out_dir, exc, state):
    """The NoRoomError of a run that found no room, after keeping its state (rundir.salvage)."""
    from rundir.kept_state import keep_state
    kept, why_not = keep_state(out_dir, state)
    kept_text = (f"the pile's final state is kept in {kept} (python -m rundir.salvage {kept} "
                 f"--out {out_dir} writes the run from it)" if kept else
                 f"the pile's final state could not be kept either ({why_not})")
    return NoRoomError(f"no room on disk to write the run to {out_dir} "
                       f"({os.strerror(exc.errno)}; {free_bytes_text(out_dir)}): nothing was "
                       f"written there; {kept_text}", kept)


def free_bytes_text(path):
    """'N MB free on the file system of path' (or why that is unknown), for error lines."""
    path = Path(path).absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    try:
        return f"{shutil.disk_usage(path).free / 1e6:.3g} MB free on the file system of {path}"
    except OSError as exc:
        return f"free room on {path} unknown: {exc.strerror}"


def file_record(path, data=None):
    """{bytes, sha256[, rows]} of a file (data: its bytes, when already read)."""
    path = Path(path)
    if data is None:
        data = path.read_bytes()
    rec = {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    if path.suffix == TABLE_SUFFIX:
        rec["rows"] = max(data.count(b"\n") - 1, 0)
    return rec


def record_files(run_dir):
    """{relative path: file_record} of every file under run_dir but run.json, sorted."""
    run_dir = Path(run_dir)
    files = (p for p in sorted(run_dir.rglob("*")) if p.is_file())
    return {p.relative_to(run_dir).as_posix(): file_record(p) for p in files
            if p.relative_to(run_dir).as_posix() != "run.json"}


def record_digest(info):
    """sha256 of run.json's fields but record_sha256, as canonical JSON."""
    rest = {k: v for k, v in info.items() if k != "record_sha256"}
    text = json.dumps(rest, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def write_run_json(run_dir, info):
    """run.json of run_dir: info with the record of the directory's other files."""
    info = dict(info)
    info["files"] = record_files(run_dir)
    info.pop("record_sha256", None)
    # the digest of what a reader will parse (JSON turns tuples into lists, int keys into text)
    info["record_sha256"] = record_digest(json.loads(json.dumps(info)))
    (Path(run_dir) / "run.json").write_text(json.dumps(info, indent=2, sort_keys=False) + "\n")


def complete_run_info(run_info, scene, n_particles):
    from scene.load import scene_hash
    import datetime

    info = {k: None for k in RUN_JSON_FIELDS}
    info.update(run_info)
    info["contract_version"] = CONTRACT_VERSION
    info["scene_name"] = scene["name"]
    info["scene_sha256"] = scene_hash(scene)
    info["n_particles"] = n_particles
    steps, wall = info.get("steps") or 0, info.get("wall_time_s")
    if steps and wall is not None and n_particles:
        info["ns_per_particle_step"] = wall * 1e9 / (steps * n_particles)
    info.setdefault("git_revision", None)
    if info["git_revision"] is None:
        info["git_revision"] = git_revision()
    info["created_utc"] = datetime.datetime.now(datetime.timezone.utc).isoformat(
        timespec="seconds")
    return info


def holds_finished_run(run_dir):
    """True when run_dir holds a run whose run.json says status ok."""
    p = Path(run_dir) / "run.json"
    try:
        return p.is_file() and json.loads(p.read_text()).get("status") == "ok"
    except (OSError, ValueError):
        return False


def failed_record_dir(out_dir):
    """Where a failure of a run meant for out_dir is recorded when out_dir must stay as it is
    (it holds a finished run, or Snakemake owns it): the sibling <name>.failed."""
    out_dir = Path(out_dir)
    return out_dir.parent / f"{out_dir.name}.failed"


def write_failed_run(out_dir, run_info, scene, reason, diagnostics=None):
    """A run directory that records a failure: run.json (status failed) and the scene only.
    A failure never replaces a finished run: when out_dir holds one, the record goes to
    failed_record_dir(out_dir).  Returns the directory written."""
    if holds_finished_run(out_dir):
        out_dir = failed_record_dir(out_dir)
    tmp = staging_dir(out_dir)
    try:
        (tmp / "scene.yaml").write_text(yaml.safe_dump(scene, sort_keys=False))
        info = complete_run_info(dict(run_info, status="failed", reason=reason,
                                      diagnostics=diagnostics), scene,
                                 n_particles=scene["particles"]["count"])
        write_run_json(tmp, info)
        commit_dir(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return Path(out_dir)


def read_run_info(run_dir):
    """run.json of a run directory (finished or failed), checked against its own
    record_sha256, with every file it records there and of its recorded size: RunFileError (one
    line) for a missing, unreadable, cut or altered one.  The tables are not read."""
    info, files = open_run(run_dir, require_ok=False)
    files.check_sizes()
    return info


def load_run_json(run_dir):
    """run.json of a run directory, checked against its own record_sha256 (RunFileError, one
    line, for one that is missing, unreadable or altered)."""
    p = Path(run_dir) / "run.json"
    if not p.is_file():
        if Path(run_dir).is_dir() or not Path(run_dir).exists():
            raise RunDirError(f"{run_dir} is not a run directory (no run.json)")
        raise RunDirError(f"{run_dir} is not a run directory (not a directory)")
    try:
        info = json.loads(read_bytes(p))
    except ValueError as exc:
        raise RunFileError(p, f"not valid JSON ({exc}): the file is cut short or altered") from None
    if not isinstance(info, dict):
        raise RunFileError(p, "not a JSON object")
    recorded = info.get("record_sha256")
    if recorded is not None and recorded != record_digest(info):
        raise RunFileError(p, "altered: its fields do not match its record_sha256")
    return info


def read_bytes(path):
    """The bytes of a file, or RunFileError naming it (missing, permission denied, ...)."""
    try:
        return Path(path).read_bytes()
    except FileNotFoundError:
        raise RunFileError(path, "missing") from None
    except IsADirectoryError:
        raise RunFileError(path, "is a directory, not a file") from None
    except OSError as exc:
        raise RunFileError(path, f"cannot be read: {exc.strerror}") from None


class RunFiles:
    """The files of one run directory, each checked against run.json's record as it is read.

    A run without the record (written before it) reads unchecked, with one
    UnrecordedRunWarning; with the record, a file it lists must be there whole (check_sizes is
    the cheap look at all of them, by size; read checks the bytes it reads by sha256) and a
    file it does not list is not part of the run."""

    def __init__(self, run_dir, info):
        self.dir = Path(run_dir)
        self.record = info.get("files")
        if self.record is None:
            warnings.warn(f"{self.dir}: run.json has no record of its files (a writer "
                          f"without it): read without checks", UnrecordedRunWarning,
                          stacklevel=3)

    def has(self, name):
        return (self.dir / name).is_file() if self.record is None else name in self.record

    def check_sizes(self):
        """RunFileError for the first recorded file that is missing or of the wrong size."""
        for name, rec in (self.record or {}).items():
            path = self.dir / name
            try:
                size = path.stat().st_size
            except FileNotFoundError:
                raise RunFileError(path, missing_problem(rec)) from None
            except OSError as exc:
                raise RunFileError(path, f"cannot be read: {exc.strerror}") from None
            if size != rec["bytes"]:
                raise RunFileError(path, size_problem(size, rec["bytes"]))

    def read(self, name):
        """The checked bytes of the run's file name (a path relative to the run directory)."""
        path = self.dir / name
        if self.record is not None and name not in self.record:
            raise RunFileError(path, "not part of the run (run.json has no record of it)")
        rec = None if self.record is None else self.record[name]
        try:
            data = read_bytes(path)
        except RunFileError as exc:
            if rec is not None and exc.problem == "missing":
                raise RunFileError(path, missing_problem(rec)) from None
            raise
        if rec is not None:
            if len(data) != rec["bytes"]:
                raise RunFileError(path, size_problem(len(data), rec["bytes"]))
            if hashlib.sha256(data).hexdigest() != rec["sha256"]:
                raise RunFileError(path, f"altered: its sha256 differs from run.json's record "
                                         f"(same size, {rec['bytes']} bytes)")
        return data

    def table(self, name, columns=None):
        """A checked CSV file of the run as a DataFrame (RunFileError for an unreadable one, a
        wrong row count or missing columns)."""
        data = self.read(name)
        path = self.dir / name
        import pandas as pd
        try:
            df = pd.read_csv(io.BytesIO(data))
        except (ValueError, UnicodeDecodeError) as exc:    # pandas' EmptyDataError, ParserError
            raise RunFileError(path, f"unreadable CSV ({one_line(exc)})") from None
        rec = (self.record or {}).get(name)
        if rec is not None and "rows" in rec and len(df) != rec["rows"]:
            raise RunFileError(path, f"{len(df)} rows read, run.json records {rec['rows']}")
        if columns is not None:
            missing = [c for c in columns if c not in df.columns]
            if missing:
                raise RunFileError(path, f"lacks columns {missing}")
        return df

    def yaml(self, name):
        data = self.read(name)
        try:
            return yaml.safe_load(data)
        except yaml.YAMLError as exc:
            raise RunFileError(self.dir / name, f"unreadable YAML ({one_line(exc)})") from None


def missing_problem(rec):
    return f"missing (run.json records {rec['bytes']} bytes)"


def size_problem(size, recorded):
    if size < recorded:
        return f"truncated: {size} bytes, run.json records {recorded}"
    return f"longer than recorded: {size} bytes, run.json records {recorded}"


def open_run(run_dir, require_ok=True):
    """(info, RunFiles) of a run directory, refused when it records a failed run."""
    run_dir = Path(run_dir)
    info = load_run_json(run_dir)
    if require_ok and info.get("status") != "ok":
        raise RunDirError(f"run {run_dir} failed: {one_line(info.get('reason'))}")
    return info, RunFiles(run_dir, info)


def read_run(run_dir, require_ok=True):
    """Load a run directory: {info, scene, particles, base_contacts, timeseries (or None),
    pair_contacts (or None), dir, and clump_members for clump grains}.  Every recorded file is looked at (its size) and every file
    read is checked by its sha256: RunFileError (one line) for a missing, cut or altered one."""
    info, files = open_run(run_dir, require_ok)
    files.check_sizes()
    scene = files.yaml("scene.yaml")
    particles = files.table("particles.csv", PARTICLE_COLUMNS)
    base = files.table("base_contacts.csv", BASE_CONTACT_COLUMNS)
    ts = files.table("timeseries.csv") if files.has("timeseries.csv") else None
    pc = files.table("pair_contacts.csv") if files.has("pair_contacts.csv") else None
    out = {"info": info, "scene": scene, "particles": particles, "base_contacts": base,
           "timeseries": ts, "pair_contacts": pc, "dir": files.dir}
    if files.has("clump_members.csv"):
        out["clump_members"] = files.table("clump_members.csv", CLUMP_MEMBER_COLUMNS)
    return out


def read_snapshots(run_dir):
    """[(t_s, DataFrame)] of a run's snapshots, [] when it has none; each file checked against
    run.json's record as read_run checks its tables."""
    info, files = open_run(run_dir, require_ok=False)
    if not files.has("snapshots/index.csv"):
        return []
    index = files.table("snapshots/index.csv", ("snapshot", "t_s"))
    return [(row.t_s, files.table(f"snapshots/{int(row.snapshot):05d}.csv"))
            for row in index.itertuples()]


def verify_run(run_dir, require_ok=True):
    """Check every file of a run directory against run.json's record (the sha256 of each: a
    file whose bytes are those written has the rows and columns written).  Returns {files,
    bytes, recorded}; RunDirError (one line) for the first problem.  A run without the record
    is read through (its tables parse), with its UnrecordedRunWarning, and says recorded False."""
    info, files = open_run(run_dir, require_ok)
    if files.record is None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UnrecordedRunWarning)
            if info.get("status") == "ok":
                read_run(run_dir, require_ok)
            read_snapshots(run_dir)
        return {"files": None, "bytes": None, "recorded": False}
    if info.get("status") == "ok":
        for name in ("scene.yaml", "particles.csv", "base_contacts.csv"):
            if name not in files.record:
                raise RunFileError(files.dir / name, "not in run.json's record of files")
    files.check_sizes()
    for name in files.record:
        files.read(name)
    return {"files": len(files.record), "bytes": sum(r["bytes"] for r in files.record.values()),
            "recorded": True}
