"""Runs fuzz cases in worker subprocesses under a watchdog and classifies their outcomes.

A case is ``(entry, kwargs)``: :mod:`.entries` maps ``entry`` to a function that builds the
rrplane objects from ``kwargs`` and calls the API. The parent pickles a batch of cases to a
file; a worker (``python -m fuzz.harness BATCH``) runs them in order and prints one
JSON line per finished case. The parent reads the lines with a per-case timeout: a case that
does not finish in time is a hang, a worker that dies (signal, abort, non-zero status) crashed
on the case it was running; either way the worker is restarted after that case.

Outcomes (``status``):

* ``ok``: a result, every array finite (checked by :func:`check_finite`), the entry's own
  checks (shape, consistency) passed;
* ``error``: an :class:`rrplane.RrplaneError` (the message is kept for the report);
* ``memory``: MemoryError (acceptable only for memory-sized cases);
* failures: ``nonfinite``, ``wrong`` (an entry check failed), ``exception`` (any other
  exception type, PanicException included), ``hang``, ``crash``.
"""

from __future__ import annotations

import json
import os
import pickle
import re
import select
import subprocess
import sys
import tempfile
import time
import traceback
from collections import Counter, defaultdict
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
#: How pytest imported this package (``fuzz`` with the tests/ directory on sys.path): the
#: worker imports it by the same name, so pickled cases load there.
PACKAGE = __name__.rpartition(".")[0] or "fuzz"

#: Cases tried, per entry point (read by conftest's terminal summary).
COUNTS: Counter[str] = Counter()
#: Outcome statuses, per entry point.
STATUSES: dict[str, Counter[str]] = defaultdict(Counter)
#: Every failure class found in this session: key -> (count, shortest reproducer).
FAILURES: dict[str, list[Any]] = {}

FAILURE_STATUSES = ("nonfinite", "wrong", "exception", "hang", "crash", "panicked")
#: Text on a worker's stderr that means a panic or a fatal error, whatever the case returned.
FATAL_MARKS = ("panicked", "PanicException", "Fatal Python error")


class Wrong(AssertionError):
    """An entry's own check failed: a result that is finite but not what the API documents."""


@dataclass
class Case:
    entry: str
    kwargs: dict[str, Any]
    memory_ok: bool = False
    #: RLIMIT_AS for this case in bytes (memory-sized cases), else None.
    rlimit_as: int | None = None
    #: The entry point counted and reported (default: ``entry``), e.g. "Platform.station".
    label: str = ""
    #: Names of further exception types that count as a refusal (the private binding's
    #: argument errors, ValueError/TypeError), never PanicException or SystemError.
    tolerate: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return self.label or self.entry


@dataclass
class Outcome:
    case: Case
    status: str
    detail: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def failed(self) -> bool:
        if self.status == "memory":
            return not self.case.memory_ok
        return self.status in FAILURE_STATUSES


# ---------------------------------------------------------------------------------------------
# checks used inside the worker


def check_finite(obj: Any, path: str = "result", seen: set[int] | None = None) -> None:
    """Raise Wrong naming the first non-finite number reachable from ``obj``."""
    seen = set() if seen is None else seen
    if id(obj) in seen:
        return
    seen.add(id(obj))
    if obj is None or isinstance(obj, (str, bytes, bool)):
        return
    if isinstance(obj, (int, np.integer)):
        return
    if isinstance(obj, (float, np.floating, complex, np.complexfloating)):
        if not np.isfinite(obj):
            raise Wrong(f"non-finite {path} = {obj!r}")
        return
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fc":
            bad = ~np.isfinite(obj)
            if bad.any():
                i = np.unravel_index(int(np.flatnonzero(bad.reshape(-1))[0]), obj.shape)
                raise Wrong(f"non-finite {path}{list(i)} = {obj[i]!r} "
                            f"({int(bad.sum())} of {obj.size} values)")
        elif obj.dtype.kind == "O":
            for i, v in enumerate(obj.reshape(-1)):
                check_finite(v, f"{path}.flat[{i}]", seen)
        return
    if type(obj).__name__ == "Dataset" and hasattr(obj, "data_vars"):
        # A sweep flags each design whose torques were not finite (nonfinite = 1, issue 10):
        # its peaks and integrals are NaN by design. Anything else must be finite, and a
        # flagged design must really be NaN somewhere (never a finite number passed as fine).
        flagged = None
        if "nonfinite" in obj.data_vars:
            flagged = np.asarray(obj["nonfinite"].values) == 1.0
        for name, var in {**dict(obj.data_vars), **dict(obj.coords)}.items():
            values = np.asarray(var.values)
            if flagged is not None and name in obj.data_vars and values.shape == flagged.shape:
                values = np.where(flagged, 0.0, values)
            check_finite(values, f"{path}[{name!r}]", seen)
        return
    if isinstance(obj, dict):
        for k, v in obj.items():
            check_finite(v, f"{path}[{k!r}]", seen)
        return
    if isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            check_finite(v, f"{path}[{i}]", seen)
        return
    if is_dataclass(obj):
        for f in fields(obj):
            check_finite(getattr(obj, f.name), f"{path}.{f.name}", seen)
        return


def _short(text: str, n: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[:n] + "..."


def run_one(case: Case) -> dict[str, Any]:
    """Run one case in this (worker) process; the JSON-able outcome."""
    import rrplane

    from . import entries

    if case.rlimit_as is not None:
        import resource

        _, hard = resource.getrlimit(resource.RLIMIT_AS)
        resource.setrlimit(resource.RLIMIT_AS, (case.rlimit_as, hard))
    fn = entries.ENTRIES[case.entry]
    try:
        result = fn(**case.kwargs)
        check_finite(result)
    except Wrong as exc:
        status = "nonfinite" if str(exc).startswith("non-finite") else "wrong"
        return {"status": status, "detail": _short(exc, 500)}
    except rrplane.RrplaneError as exc:
        return {"status": "error", "detail": f"{type(exc).__name__}: {_short(exc)}"}
    except MemoryError as exc:
        return {"status": "memory", "detail": f"MemoryError: {_short(exc)}"}
    except BaseException as exc:  # noqa: BLE001 - PanicException is a BaseException
        if isinstance(exc, KeyboardInterrupt):
            raise
        if type(exc).__name__ in case.tolerate:
            return {"status": "error", "detail": f"{type(exc).__name__}: {_short(exc)}"}
        tb = traceback.extract_tb(exc.__traceback__)
        where = f"{Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else "?"
        return {"status": "exception",
                "detail": f"{type(exc).__module__}.{type(exc).__name__} at {where}: "
                          f"{_short(exc)}"}
    finally:
        if case.rlimit_as is not None:
            import resource

            _, hard = resource.getrlimit(resource.RLIMIT_AS)
            resource.setrlimit(resource.RLIMIT_AS, (hard, hard))
    return {"status": "ok", "detail": ""}


def _worker_main(batch_path: str, start: int) -> None:
    with open(batch_path, "rb") as f:
        cases: list[Case] = pickle.load(f)
    # the protocol gets its own descriptor; whatever the code under test prints goes to stderr
    out = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    for i in range(start, len(cases)):
        out.write(json.dumps({"start": i}) + "\n")
        out.flush()
        sys.stderr.flush()
        pos = os.lseek(2, 0, os.SEEK_CUR)
        res = run_one(cases[i])
        sys.stderr.flush()
        end = os.lseek(2, 0, os.SEEK_CUR)
        said = os.pread(2, min(end - pos, 1 << 16), pos).decode("utf-8", "replace")
        marks = [m for m in FATAL_MARKS if m in said]
        if marks:
            res = {"status": "panicked",
                   "detail": f"{res['status']} ({_short(res['detail'], 150)}) but stderr says "
                             f"{marks[0]!r}: {_short(said, 300)}"}
        res["index"] = i
        out.write(json.dumps(res) + "\n")
        out.flush()


# ---------------------------------------------------------------------------------------------
# the parent side


def _spawn(batch_path: str, start: int, env: dict[str, str]) -> subprocess.Popen[bytes]:
    # stderr goes to a file: a pipe nobody reads would block a worker that warns a lot
    err = open(batch_path + f".{start}.err", "w+")  # noqa: SIM115 - closed by _stderr
    proc = subprocess.Popen(
        [sys.executable, "-X", "faulthandler", "-c",
         f"import sys; from {PACKAGE}.harness import _worker_main; "
         f"_worker_main(sys.argv[1], int(sys.argv[2]))", batch_path, str(start)],
        cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=err, start_new_session=True,
    )
    proc.errfile = err  # type: ignore[attr-defined]
    return proc


def _stderr(proc: subprocess.Popen[bytes]) -> str:
    f = proc.errfile  # type: ignore[attr-defined]
    f.flush()
    f.seek(0)
    text = f.read()
    f.close()
    return text


def _kill(proc: subprocess.Popen[bytes]) -> str:
    import signal

    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    try:
        proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        pass
    return _stderr(proc)


def run_cases(cases: list[Case], timeout: float = 6.0, startup: float = 60.0,
              threads: str | None = "2") -> list[Outcome]:
    """Run ``cases`` in worker subprocesses; one Outcome per case, in order.

    ``timeout`` bounds each case (s); ``startup`` the worker's import time. Both are
    multiplied by ``RRPLANE_ADVERSARIAL_TIMEOUT_SCALE`` (default 2): a legitimate case of a
    few seconds on a busy 2-core machine must not read as a hang, while a real hang (no
    answer at all) is still caught.
    """
    scale = float(os.environ.get("RRPLANE_ADVERSARIAL_TIMEOUT_SCALE", "2"))
    timeout, startup = timeout * scale, startup * scale
    here = Path(__file__).resolve().parent
    top = here.parents[len(PACKAGE.split(".")) - 1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(top), os.environ.get(
        "PYTHONPATH", "")]), "PYTHONFAULTHANDLER": "1"}
    if threads is not None:
        env["RAYON_NUM_THREADS"] = threads
    outcomes: dict[int, Outcome] = {}
    with tempfile.TemporaryDirectory(prefix="rrplane-adv-") as tmp:
        batch = os.path.join(tmp, "batch.pkl")
        with open(batch, "wb") as f:
            pickle.dump(cases, f)
        start = 0
        while start < len(cases):
            proc = _spawn(batch, start, env)
            assert proc.stdout is not None
            current: int | None = None
            nxt = start
            began = time.monotonic()
            limit = startup + timeout
            fd = proc.stdout.fileno()
            buf = b""
            pending: list[bytes] = []
            eof = False
            while True:
                # read the pipe unbuffered: a buffered readline() would keep lines that
                # select() cannot see, and a finished case would look like a hang
                if not pending and not eof:
                    left = limit - (time.monotonic() - began)
                    if left <= 0:
                        err = _kill(proc)
                        i = nxt if current is None else current
                        outcomes[i] = Outcome(cases[i], "hang",
                                              f"no result within {timeout:g} s" + _tail(err))
                        start = i + 1
                        break
                    ready, _, _ = select.select([fd], [], [], min(left, 1.0))
                    if not ready:
                        continue
                    data = os.read(fd, 1 << 16)
                    if not data:
                        eof = True
                    buf += data
                    *lines, buf = buf.split(b"\n")
                    pending.extend(lines)
                    continue
                if not pending:  # eof: the worker died
                    rc = proc.wait()
                    err = _stderr(proc)
                    i = nxt if current is None else current
                    if current is None and nxt > start:  # died between cases: go on
                        start = nxt
                        break
                    how = f"killed by signal {-rc}" if rc < 0 else f"exit status {rc}"
                    if current is None:  # the worker itself cannot start: give up the batch
                        for j in range(i, len(cases)):
                            outcomes[j] = Outcome(cases[j], "crash", "worker did not start: "
                                                  + how + _tail(err))
                        start = len(cases)
                        break
                    outcomes[i] = Outcome(cases[i], "crash", how + _tail(err))
                    start = i + 1
                    break
                line = pending.pop(0).decode("utf-8", "replace")
                if not line.startswith("{"):
                    continue
                msg = json.loads(line)
                if "start" in msg:
                    current = msg["start"]
                    began = time.monotonic()
                    limit = timeout
                    continue
                i = msg["index"]
                outcomes[i] = Outcome(cases[i], msg["status"], msg["detail"])
                current = None
                nxt = i + 1
                if i == len(cases) - 1:
                    proc.wait()
                    _stderr(proc)
                    start = len(cases)
                    break
    result = [outcomes[i] for i in range(len(cases))]
    for o in result:
        COUNTS[o.case.name] += 1
        STATUSES[o.case.name][o.status] += 1
    return result


def _tail(err: str) -> str:
    keep = [ln for ln in err.splitlines() if ln.strip()][-6:]
    return (": " + " | ".join(keep)) if keep else ""


_NUM = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|nan|inf", re.IGNORECASE)


def failure_key(o: Outcome) -> str:
    """The failure class of an outcome: entry, status and the message with numbers blanked."""
    detail = o.detail
    if o.status in ("hang", "crash"):
        detail = detail.split(":")[0]
    detail = re.sub(r"\[[^\]]*\]", "[…]", detail)
    detail = re.sub(r"\([^()]*\)", "(…)", detail)
    detail = _NUM.sub("#", detail)
    detail = re.sub(r"'[^']*'", "'…'", detail)
    detail = re.sub(r"array\(.*", "array(…)", detail)
    return f"{o.case.name} | {o.status} | {detail[:140]}"


def reproducer(case: Case) -> str:
    """Python source that reproduces a case (the entry function's call)."""
    args = ", ".join(f"{k}={_fmt(v)}" for k, v in case.kwargs.items())
    lim = f"  # under RLIMIT_AS={case.rlimit_as}" if case.rlimit_as else ""
    return f"entries.{case.entry}({args}){lim}"


def _fmt(v: Any) -> str:
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k!r}: {_fmt(x)}" for k, x in v.items()) + "}"
    if isinstance(v, tuple):
        return "(" + ", ".join(_fmt(x) for x in v) + ("," if len(v) == 1 else "") + ")"
    if isinstance(v, list) and len(v) <= 8:
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, np.ma.MaskedArray):
        return f"np.ma.masked_array({v.data.tolist()!r}, mask={np.ma.getmaskarray(v).tolist()})"
    if isinstance(v, np.ndarray):
        if v.size > 8:
            return f"<array shape={v.shape} dtype={v.dtype} first={v.reshape(-1)[:3].tolist()}>"
        return f"np.array({v.tolist()!r}, dtype={str(v.dtype)!r})".replace("\n", " ")
    r = repr(v)
    return r if len(r) <= 200 else r[:200] + "..."


def assert_no_failures(outcomes: list[Outcome], label: str) -> None:
    """Record failure classes and fail the test listing each with its shortest reproducer."""
    classes: dict[str, list[Any]] = {}
    for o in outcomes:
        if not o.failed:
            continue
        key = failure_key(o)
        rep = reproducer(o.case)
        entry = classes.setdefault(key, [0, rep, o.detail])
        entry[0] += 1
        if len(rep) < len(entry[1]):
            entry[1], entry[2] = rep, o.detail
    for key, (count, rep, detail) in classes.items():
        g = FAILURES.setdefault(key, [0, rep, detail, label])
        g[0] += count
        if len(rep) < len(g[1]):
            g[1], g[2] = rep, detail
    if classes:
        lines = [f"{label}: {sum(c[0] for c in classes.values())} of {len(outcomes)} cases "
                 f"failed, {len(classes)} classes:"]
        for key, (count, rep, detail) in sorted(classes.items()):
            lines.append(f"- [{count}x] {key}\n    {rep}\n    -> {_short(detail, 400)}")
        raise AssertionError("\n".join(lines))


