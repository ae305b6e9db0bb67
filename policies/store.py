"""Saving and loading what a policy learned: one ``.npz`` file per policy, written atomically.

The file holds the policy's state arrays plus a ``__meta__`` entry (JSON: format, version, policy
kind, state version). Loading never unpickles (``allow_pickle=False``); a corrupt file, another
kind, or another state version is a :class:`PolicyStateError` naming the file — and such a file
is never overwritten silently. A crash while saving leaves the previous file intact: the new
state goes to a temporary file beside it, is flushed to disk, and replaces the old one in one
rename. ::

    save_state(Path("profiles/alice/adjust_type.npz"), policy)
    load_state(Path("profiles/alice/adjust_type.npz"), policy)
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import FileError, PolicyStateError
from hrc.files import write_bytes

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
    arrays["__plain__"] = np.frombuffer(json.dumps(plain).encode(), dtype=np.uint8)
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


def load_state(path: Path, policy: Policy) -> None:
    """Restore ``policy`` from ``path``; raises :class:`PolicyStateError` when the file is unusable."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, EOFError) as exc:
        raise PolicyStateError(f"{path}: not a readable policy state ({exc})") from None
    try:
        meta = json.loads(arrays.pop("__meta__").tobytes().decode())
        plain = json.loads(arrays.pop("__plain__").tobytes().decode())
    except (KeyError, ValueError) as exc:
        raise PolicyStateError(f"{path}: not a policy state written by hrc ({exc})") from None
    if meta.get("format") != FORMAT or meta.get("format_version") != FORMAT_VERSION:
        raise PolicyStateError(
            f"{path}: unsupported format {meta.get('format')!r} v{meta.get('format_version')}"
        )
    if meta.get("kind") != policy.kind:
        raise PolicyStateError(f"{path}: holds a '{meta.get('kind')}' policy, not '{policy.kind}'")
    if meta.get("state_version") != policy.state_version:
        raise PolicyStateError(
            f"{path}: state version {meta.get('state_version')}, "
            f"this '{policy.kind}' reads {policy.state_version}"
        )
    try:
        policy.load({**plain, **arrays})
    except (KeyError, ValueError, TypeError) as exc:
        raise PolicyStateError(f"{path}: {exc}") from None
