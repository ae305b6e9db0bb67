"""The policies of one run: built once from the tree's ``policies:`` section, kept across episodes
(learning carries over), loaded from and saved to a profile folder.

Each policy has a slot holding the decision that awaits its reward: a ``choose`` node puts it
there, a ``reward`` node delivers the reward to it and clears it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hrc.policies.policy import Decision, Policy
from hrc.policies.registry import policy_kinds
from hrc.policies.store import load_state, save_state

from ..spec import TreeSpec


@dataclass
class PolicySlot:
    """A policy of the run and its decision waiting for a reward."""

    name: str
    policy: Policy
    pending: Decision | None = None
    pending_path: str = ""
    decisions: int = 0
    rewards: list[float] = field(default_factory=list)


def build_policies(tree: TreeSpec, seed: int) -> dict[str, PolicySlot]:
    """Instantiate the tree's policies, each with its own generator derived from the run's seed."""
    kinds = policy_kinds()
    slots = {}
    for i, (name, spec) in enumerate(sorted(tree.policies.items())):
        rng = np.random.default_rng(np.random.SeedSequence([seed, 7, i]))
        slots[name] = PolicySlot(name, kinds[spec.kind](rng, **spec.params))
    return slots


def load_profile(slots: dict[str, PolicySlot], folder: Path) -> list[str]:
    """Restore each policy whose state file exists in ``folder``; returns the names restored."""
    restored = []
    for name, slot in slots.items():
        path = Path(folder) / f"{name}.npz"
        if path.exists():
            load_state(path, slot.policy)
            restored.append(name)
    return restored


def save_profile(slots: dict[str, PolicySlot], folder: Path) -> None:
    """Save every policy's state to ``folder/<name>.npz`` (atomically, one file each)."""
    for name, slot in slots.items():
        save_state(Path(folder) / f"{name}.npz", slot.policy)


def episode_summary(slots: dict[str, PolicySlot], before: dict[str, tuple[int, int]]) -> dict[str, Any]:
    """Per-policy decision count and rewards of the episode (counts taken since ``before``)."""
    out = {}
    for name, slot in slots.items():
        d0, r0 = before.get(name, (0, 0))
        rewards = slot.rewards[r0:]
        out[name] = {
            "decisions": slot.decisions - d0,
            "rewards": len(rewards),
            "reward_sum": round(float(sum(rewards)), 9),
            "reward_mean": round(float(np.mean(rewards)), 9) if rewards else None,
        }
    return out
