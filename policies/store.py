"""Saving and loading what a policy learned: one ``.npz`` file per policy, written atomically.

The file holds the policy's state arrays plus a ``__meta__`` entry (JSON: format, version, policy
kind, state version). Loading never unpickles (``allow_pickle=False``); a corrupt file, another
kind, or another state version is a :class:`PolicyStateError` naming the file — and such a file
is never overwritten silently — unless the policy's ``migrate_state(state, version)`` returns
the state in its own layout (eIRL reads its version 1 so). A crash while saving leaves the
previous file intact: the new state goes to a temporary file beside it, is flushed to disk, and
replaces the old one in one rename. ::

    save_state(Path("profiles/alice/adjust_type.npz"), policy)
    load_state(Path("profiles/alice/adjust_type.npz"), policy)
"""

from __future__ import annotations

import io
import json
import math
import re
import struct
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import numpy.lib.format as npformat

from hrc.errors import FileError, PolicyError, PolicyStateError
from hrc.files import read_bytes, write_bytes

from .policy import Policy

FORMAT = "hrc-policy-state"
FORMAT_VERSION = 1


def _encode(state: dict[str, Any]) -> dict[str, np.ndarray]:
    arrays: dict[str, np.ndarray] = {}
    plain: dict[str, Any] = {}
    for key, value in state.items():
        if isinstance(value, np.ndarray):
            if value.dtype == object:
                raise PolicyStateError(
                    f"state '{key}' is an object array; only numbers and strings can be saved"
                )
            arrays[key] = value
        else:
            plain[key] = value
    try:  # strict JSON: a NaN saved here could never be loaded again (the reader refuses it)
        text = json.dumps(plain, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise PolicyStateError(f"the policy's state cannot be saved: {exc}") from None
    arrays["__plain__"] = np.frombuffer(text.encode(), dtype=np.uint8)
    return arrays


def state_bytes(policy: Policy) -> bytes:
    """The contents of the ``.npz`` file of ``policy.state()``."""
    meta = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "kind": policy.kind,
        "state_version": policy.state_version,
    }
    arrays = _encode(policy.state())
    arrays["__meta__"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)  # type: ignore[arg-type]  # numpy stubs type **kwds as allow_pickle
    return buffer.getvalue()


def save_state(path: Path, policy: Policy) -> None:
    """Write ``policy.state()`` to ``path`` atomically (through :func:`hrc.files.write_bytes`)."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FileError(f"cannot write {path}: folder {path.parent}: {exc.strerror or exc}") from None
    write_bytes(path, state_bytes(policy), what="policy state")


#: Caps on what a policy state file may hold, checked before anything is decompressed or loaded.
MAX_STATE_FILE_BYTES = 64 * 1024 * 1024
MAX_STATE_ARRAY_BYTES = 256 * 1024 * 1024  # all arrays together, decompressed
MAX_STATE_ENTRIES = 1024
MAX_JSON_BYTES = 1024 * 1024
MAX_JSON_DEPTH = 32
MAX_JSON_INT_DIGITS = 30
_ARRAY_KINDS = "biufcUS?"  # numbers, booleans, strings: never objects or raw records
_ENTRY_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]{0,127}")


def _read_entries(path: Path, data: bytes) -> dict[str, np.ndarray]:
    """The arrays of the ``.npz`` bytes ``data``, each header checked (name, dtype, shape, size
    within the caps) before its data is decompressed; never unpickles."""
    arrays: dict[str, np.ndarray] = {}
    budget = MAX_STATE_ARRAY_BYTES
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        members = archive.infolist()
        if len(members) > MAX_STATE_ENTRIES:
            raise PolicyStateError(f"{path}: more than {MAX_STATE_ENTRIES} entries; refused")
        for member in members:
            name = member.filename[:-4] if member.filename.endswith(".npy") else ""
            if not _ENTRY_NAME.fullmatch(name) or name in arrays:
                raise PolicyStateError(f"{path}: bad entry name {member.filename[:80]!r}")
            with archive.open(member) as stream:
                version = npformat.read_magic(stream)
                if version == (1, 0):
                    shape, fortran, dtype = npformat.read_array_header_1_0(stream)
                elif version == (2, 0):
                    shape, fortran, dtype = npformat.read_array_header_2_0(stream)
                else:
                    raise PolicyStateError(f"{path}: entry '{name}' has npy format {version}; refused")
                if dtype.hasobject or dtype.kind not in _ARRAY_KINDS or dtype.fields is not None:
                    why = f"entry '{name}' has dtype {dtype}; only numbers and strings"
                    raise PolicyStateError(f"{path}: {why}")
                count = math.prod(shape)
                size = count * dtype.itemsize
                if size > budget:
                    raise PolicyStateError(
                        f"{path}: entry '{name}' claims {size} bytes; the arrays may hold "
                        f"{MAX_STATE_ARRAY_BYTES} in all; refused"
                    )
                budget -= size
                raw = stream.read(size)
                if len(raw) != size:
                    raise PolicyStateError(f"{path}: entry '{name}' is truncated")
            array = np.frombuffer(raw, dtype=dtype, count=count).copy()
            arrays[name] = array.reshape(shape, order="F" if fortran else "C")
    return arrays


def _bounded_int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_JSON_INT_DIGITS:
        raise ValueError(f"an integer of {len(text)} digits")
    return int(text)


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text[:20]} is out of range")
    return value


def _refuse_constant(text: str) -> Any:
    raise ValueError(f"{text} is not a number hrc saves")


def _json_entry(path: Path, arrays: dict[str, np.ndarray], key: str) -> dict[str, Any]:
    """The JSON object in entry ``key`` (bytes), bounded in size, nesting and numbers."""
    entry = arrays.pop(key, None)
    if entry is None:
        raise PolicyStateError(f"{path}: not a policy state written by hrc (no '{key}')")
    if entry.dtype != np.uint8 or entry.ndim != 1 or entry.size > MAX_JSON_BYTES:
        raise PolicyStateError(f"{path}: entry '{key}' is not a JSON text of at most {MAX_JSON_BYTES} bytes")
    text = entry.tobytes().decode("utf-8", errors="replace")
    depth = deepest = 0
    in_string = escaped = False
    for char in text:  # nesting checked before parsing: no recursion error, however deep
        if in_string:
            escaped, in_string = (False, True) if escaped else (char == "\\", char != '"')
        elif char == '"':
            in_string = True
        elif char in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif char in "]}":
            depth -= 1
    if deepest > MAX_JSON_DEPTH:
        raise PolicyStateError(f"{path}: entry '{key}' is nested deeper than {MAX_JSON_DEPTH} levels")
    try:
        value = json.loads(
            text, parse_int=_bounded_int, parse_float=_finite_float, parse_constant=_refuse_constant
        )
    except ValueError as exc:
        raise PolicyStateError(f"{path}: entry '{key}' is not valid JSON ({exc})") from None
    if not isinstance(value, dict):
        raise PolicyStateError(f"{path}: entry '{key}' is a {type(value).__name__}, not a mapping")
    return value


def _not_its_layout(path: Path, policy: Policy, version: Any) -> str:
    """What is said of a state whose entries a policy cannot read (a Python error is no message)."""
    return (
        f"{path}: not a state of kind '{policy.kind}' this hrc can read: its entries have other names,"
        f" types or shapes than a '{policy.kind}' policy (state version {str(version)[:20]}) saves, as"
        " if edited or written by another program; remove the file to start afresh"
    )


def load_state(path: Path, policy: Policy) -> None:
    """Restore ``policy`` from ``path``; raises :class:`PolicyStateError` when the file is unusable.

    The file is read with a byte cap (:data:`MAX_STATE_FILE_BYTES`; devices, FIFOs and ``/proc``
    refused); every entry's header is checked before it is decompressed (names, dtypes — never
    objects —, shapes, :data:`MAX_STATE_ARRAY_BYTES` in all), and the JSON entries are bounded in
    size, nesting and numbers."""
    path = Path(path)
    try:
        data = read_bytes(path, MAX_STATE_FILE_BYTES, "policy state", follow=False)
    except FileError as exc:
        raise PolicyStateError(f"{path}: not a readable policy state ({exc})") from None
    try:
        arrays = _read_entries(path, data)
    except PolicyStateError:
        raise
    except (
        zipfile.BadZipFile,
        zipfile.LargeZipFile,
        zlib.error,
        EOFError,
        OSError,
        ValueError,
        NotImplementedError,
        KeyError,
        struct.error,
        SyntaxError,
        MemoryError,
        OverflowError,
    ) as exc:
        raise PolicyStateError(f"{path}: not a readable policy state ({type(exc).__name__}: {exc})") from None
    meta = _json_entry(path, arrays, "__meta__")
    plain = _json_entry(path, arrays, "__plain__")
    if meta.get("format") != FORMAT or meta.get("format_version") != FORMAT_VERSION:
        found = f"{str(meta.get('format'))[:40]!r} v{str(meta.get('format_version'))[:20]}"
        raise PolicyStateError(f"{path}: unsupported format {found}")
    if meta.get("kind") != policy.kind:
        raise PolicyStateError(f"{path}: holds a '{str(meta.get('kind'))[:40]}' policy, not '{policy.kind}'")
    state: dict[str, Any] = {**plain, **arrays}
    if meta.get("state_version") != policy.state_version:
        try:  # a policy may read an older layout
            migrated = policy.migrate_state(state, meta.get("state_version"))
        except PolicyError as exc:
            raise PolicyStateError(f"{path}: cannot migrate: {exc}"[:400]) from None
        except (KeyError, ValueError, TypeError, AttributeError):
            raise PolicyStateError(_not_its_layout(path, policy, meta.get("state_version"))) from None
        if migrated is None:
            raise PolicyStateError(
                f"{path}: state version {str(meta.get('state_version'))[:20]}, "
                f"this '{policy.kind}' reads {policy.state_version}"
            )
        state = migrated
    try:
        policy.load(state)
    except (KeyError, ValueError, TypeError, AttributeError, OverflowError, IndexError):
        raise PolicyStateError(_not_its_layout(path, policy, policy.state_version)) from None
