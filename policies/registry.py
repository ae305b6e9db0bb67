"""Policy kinds by name: the built-ins and third-party learners, through one entry-point group.

A package adds a learner by declaring it in the group ``hrc_orchestrator.policies``::

    [project.entry-points."hrc_orchestrator.policies"]
    my_learner = "my_package.learner:MyLearner"     # a Policy subclass with kind = "my_learner"

>>> "fixed" in policy_kinds()
True
"""

from __future__ import annotations

import logging
from importlib import metadata

from hrc.errors import PolicyError

from .policy import Policy

ENTRY_POINT_GROUP = "hrc_orchestrator.policies"
_cache: dict[str, type[Policy]] | None = None
problems: list[str] = []
_log = logging.getLogger(__name__)  # learners that cannot be loaded are warned of here


def policy_kinds() -> dict[str, type[Policy]]:
    """Every installed policy kind (loaded once per process; broken plug-ins are reported)."""
    global _cache
    if _cache is None:
        kinds: dict[str, type[Policy]] = {}
        for entry in sorted(metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):
            source = f"{entry.dist.name if entry.dist else '?'} ({entry.value})"
            try:
                cls = entry.load()
                if not (isinstance(cls, type) and issubclass(cls, Policy)) or cls.kind != entry.name:
                    raise TypeError(f"not a Policy subclass with kind '{entry.name}'")
                kinds[entry.name] = cls
            except Exception as exc:  # a broken plug-in must not take the others down
                problems.append(f"policy kind '{entry.name}' from {source}: {exc}")
                _log.warning(problems[-1])
        _cache = kinds
    return _cache


def register(cls: type[Policy]) -> type[Policy]:
    """Add a policy kind in this process (a learner defined in a script or a test); returns ``cls``.

    An installed package declares its kinds in the entry-point group instead, so that ``hrc`` on
    the command line finds them too. A kind's name is its ``kind``; it must not be taken already.

    >>> from hrc.policies.baselines import Fixed
    >>> class Stubborn(Fixed):
    ...     kind = "stubborn"
    >>> register(Stubborn) is Stubborn and "stubborn" in policy_kinds()
    True
    """
    if not (isinstance(cls, type) and issubclass(cls, Policy)) or not cls.kind:
        raise PolicyError(f"{cls!r} is not a Policy subclass with a 'kind'")
    kinds = policy_kinds()
    if kinds.get(cls.kind, cls) is not cls:
        raise PolicyError(f"policy kind '{cls.kind}' is taken (by {kinds[cls.kind].__module__})")
    kinds[cls.kind] = cls
    return cls


def reset_cache() -> None:
    """Forget the loaded kinds (after installing a plug-in in a running process)."""
    global _cache
    _cache = None
