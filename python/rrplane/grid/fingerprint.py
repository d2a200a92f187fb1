"""Fingerprints: a canonical hash of a plan, so that a store belongs to exactly one sweep."""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import fields, is_dataclass
from typing import Any

import numpy as np

from .._params import shared_doc
from ..errors import ParameterError
from .names import _SWEEP_DOC
from .plan import SweepPlan, _Missing

#: Version of the store layout (part of the fingerprint). 2: N-d arrays with dimension names,
#: crc32c checksums, metadata in ``_sweep``. 3: a digest per chunk and variable binding each
#: chunk file to its place (``_sweep/digests``). Stores of other formats are refused.
STORE_FORMAT = 3


# fingerprints: a store belongs to one sweep


def _feed(h: Any, obj: Any) -> None:
    """Feed a canonical, type-tagged encoding of ``obj`` into the hash ``h``."""
    if obj is None or isinstance(obj, _Missing):
        h.update(b"N;")
    elif isinstance(obj, (bool, np.bool_)):
        h.update(b"b%d;" % int(obj))
    elif isinstance(obj, (int, np.integer)):
        h.update(b"i%d;" % int(obj))
    elif isinstance(obj, (float, np.floating)):
        h.update(b"f" + float(obj).hex().encode() + b";")
    elif isinstance(obj, str):
        data = obj.encode()
        h.update(b"s%d:" % len(data) + data)
    elif isinstance(obj, np.ndarray):
        arr = np.ascontiguousarray(obj)
        h.update(f"a{arr.dtype.str}{arr.shape}:".encode() + arr.tobytes())
    elif isinstance(obj, Mapping):
        h.update(b"d%d{" % len(obj))
        for k in sorted(obj, key=str):
            _feed(h, str(k))
            _feed(h, obj[k])
        h.update(b"}")
    elif isinstance(obj, (list, tuple)):
        h.update(b"l%d[" % len(obj))
        for x in obj:
            _feed(h, x)
        h.update(b"]")
    elif is_dataclass(obj) and not isinstance(obj, type):
        _feed(h, type(obj).__qualname__)
        _feed(h, {f.name: getattr(obj, f.name) for f in fields(obj)})
    else:
        raise ParameterError(f"cannot fingerprint {obj!r} for the store")


def _digest(obj: Any) -> str:
    h = hashlib.sha256()
    _feed(h, obj)
    return h.hexdigest()


def place_digest(fingerprint: str, variable: str, index: int, data: bytes) -> int:
    """A chunk file's digest bound to its place: its bytes, its variable, its chunk index and
    the sweep's fingerprint (BLAKE2b, 64 bits; never 0, which means "not written")."""
    h = hashlib.blake2b(digest_size=8, person=b"rrplane-chunk")
    _feed(h, (fingerprint, variable, int(index)))
    h.update(data)
    return int.from_bytes(h.digest(), "little") or 1


@shared_doc(**_SWEEP_DOC)
def fingerprint_components(plan: SweepPlan, chunk_size: int) -> dict[str, str]:
    """The digests of each group of a sweep's arguments.

    The store's fingerprint is the digest of them all.

    {chunking}

    Returns
    -------
    dict of str to str
        A digest (or the value itself, when short) per group: format, version, kind, frame,
        grid, fixed parameters, t, torque, simulate_options, reduce (with the gradient
        variables), chunk_size; wrt when given; and for a spline law its coefficients
        (``coef1``, ``coef2``). Both are groups only then, so the stores of other sweeps keep
        their fingerprints.
    """
    from .._version import __version__

    components = {
        "format": str(STORE_FORMAT),
        "version": __version__,
        "kind": plan.dynamics,
        "frame": plan.frame,
        "grid": _digest({"names": plan.names, "values": plan.values}),
        "fixed parameters": _digest({"base": plan.base, "platform": plan.platform_kind,
                                     "station": plan.station, "states": plan.states}),
        "t": (_digest(plan.t) if plan.t is not None
              else _digest({"per design": plan.per_design, "samples": plan.samples})),
        "torque": _digest(plan.torque),
        "simulate_options": _digest(plan.options),
        "reduce": ",".join(plan.variables),
        "chunk_size": str(chunk_size),
    }
    if plan.wrt:
        # only when given, so a store written before gradients existed keeps its fingerprint
        components["wrt"] = ",".join(plan.wrt)
    if plan.coefficients:
        components["coefficients"] = _digest({"law": plan.law_kind,
                                               "coef1": plan.coefficients[0],
                                               "coef2": plan.coefficients[1]})
    return components
