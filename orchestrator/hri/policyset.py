"""The ``policies:`` section and the policies of one run: built once from the section, kept across
episodes (learning carries over), loaded from and saved to a profile folder::

    policies:
      adjust: {kind: erao, layer: high}       # name: {kind, the kind's parameters}

Each policy has a slot holding the decision that awaits its reward: a ``choose`` node puts it
there, a ``reward`` node delivers the reward to it and clears it. Nodes find the slots in their
context (``context.get(POLICIES)``); after a run, :func:`run_policies` gives them by name.

A node calls a method of a policy through :func:`ask_policy`, so that a learner that raises fails
the episode at that node, naming the policy (docs/policies.md, "When a learner raises")::

    info = ask_policy(self, slot, f"the reward {reward!r}", slot.policy.learn, decision, reward)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason, Location, did_you_mean, shown
from hrc.policies.policy import Decision, Policy, PolicyError
from hrc.policies.profile import ProfileFolder
from hrc.policies.registry import policy_kinds
from hrc.policies.store import load_state, state_bytes
from hrc.source import YMap

from ..context_key import ContextKey
from ..node import Context
from ..ports import describe, parse_key
from ..registry import Registry
from ..runner import Runner
from ..section import Reporter, RunSetup, Section, Session
from ..spec import NodeSpec, TreeSpec
from ..tree_node import TreeNode

T = TypeVar("T")


@dataclass
class PolicySpec:
    """A policy instance declared under ``policies:``: its kind and parameters."""

    name: str
    kind: str
    loc: Location
    kind_loc: Location
    params: dict[str, Any] = field(default_factory=dict)
    param_locs: dict[str, Location] = field(default_factory=dict)


@dataclass
class PolicySlot:
    """A policy of the run and its decision waiting for a reward."""

    name: str
    policy: Policy
    pending: Decision | None = None
    pending_path: str = ""
    decisions: int = 0
    rewards: list[float] = field(default_factory=list)
    #: The options of the ``choose`` nodes that ask it (set when the episode's tree is built).
    options: tuple[str, ...] = ()
    #: The last decision it made and what its last update returned (the ``expression`` node reads them).
    last_decision: Decision | None = None
    last_update: dict[str, Any] = field(default_factory=dict)


#: The run's policy slots by name, shared with the nodes of every episode.
POLICIES: ContextKey[dict[str, PolicySlot]] = ContextKey("policies")


def ask_policy(
    node: TreeNode, slot: PolicySlot, asked: str | Callable[[], str], method: Callable[..., T], *args: Any
) -> T:
    """``method(*args)``: a method of ``slot``'s policy, called by ``node``; ``asked`` says what
    the policy was given, for the message (``"the reward -1.0"``, or a function that makes it
    only when it is needed).

    An exception the policy raises fails the episode at ``node``: the node finishes FAILURE with
    reason ``policy_error`` and a message that names the policy and its kind (the episode's
    ``failed_node``, ``failure_reason`` and ``failure_message``), and the exception goes on to end
    the episode (its ``error``, as any node's). A :class:`PolicyError` is bad data for that learner:
    the run then stops after the episode and exits 2 (the runner's ``policy_error``); any other
    exception is a bug of the learner, and the run's exit code is 1. A signal's stop
    (a ``BaseException``) passes through untouched.
    """
    try:
        return method(*args)
    except Exception as exc:
        kind = shown(slot.policy.kind or type(slot.policy).__name__)
        what = f"policy '{shown(slot.name)}' ({kind})"
        if callable(asked):
            asked = asked()
        if isinstance(exc, PolicyError):
            message = f"{what} refused {asked}: {shown(str(exc), 300)}"
        else:
            message = f"{what} raised {type(exc).__name__} on {asked}: {shown(str(exc), 300)}"
        node.reason = FailureReason.POLICY_ERROR
        node.feedback_message = message
        node.stop(Status.FAILURE)  # its terminate runs; the failure and its reason are counted
        raise


def build_policies(specs: dict[str, PolicySpec], seed: int) -> dict[str, PolicySlot]:
    """Instantiate the declared policies, each with its own generator derived from the run's seed."""
    kinds = policy_kinds()
    slots = {}
    for i, (name, spec) in enumerate(sorted(specs.items())):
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


def save_profile(slots: dict[str, PolicySlot], folder: ProfileFolder) -> None:
    """Save every policy's state to ``folder/<name>.npz``, all of them or none (the folder locked)."""
    folder.save({f"{name}.npz": state_bytes(slot.policy) for name, slot in slots.items()})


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


class PolicySet(Session):
    """The policies of one runner: built at the start of each run, given to every episode's
    nodes, summed up in each episode's report and saved to the profile folder after it. The
    profile folder is locked from the start of the run to its end (see :mod:`hrc.policies.profile`)."""

    def __init__(self, specs: dict[str, PolicySpec], profile_dir: Path | None):
        self.specs = specs
        self.profile_dir = profile_dir
        self.profile = ProfileFolder(profile_dir) if profile_dir is not None else None
        self.slots: dict[str, PolicySlot] = {}
        self._before: dict[str, tuple[int, int]] = {}

    def start_run(self, seed: int) -> None:
        self.slots = build_policies(self.specs, seed)
        if self.profile is not None:
            self.profile.lock()  # checked writable and not in use before episode 1
            try:
                load_profile(self.slots, self.profile.folder)  # a bad file stops the run before it starts
            except BaseException:
                self.profile.release()
                raise

    def start_episode(self, context: Context, seed: int) -> None:
        context.put(POLICIES, self.slots)
        self._before = {n: (s.decisions, len(s.rewards)) for n, s in self.slots.items()}

    def end_episode(self, context: Context) -> None:
        context.record["policies"] = episode_summary(self.slots, self._before)
        if self.profile is not None:
            try:
                save_profile(self.slots, self.profile)
            except BaseException:
                self.profile.release()
                raise

    def end_run(self) -> dict[str, Any]:
        if self.profile is not None:
            self.profile.release()
        return {}


class PoliciesSection(Section[dict[str, PolicySpec]]):
    """``policies: {name: {kind: KIND, parameter: value, ...}}``: the policies ``choose`` and
    ``recover`` nodes ask, of the kinds installed (``hrc list``)."""

    key = "policies"
    doc = "policy instances that choose nodes ask: name -> {kind, parameters}"

    def read(
        self, value: object, loc: Location, tree: TreeSpec, report: Reporter
    ) -> dict[str, PolicySpec] | None:
        if not isinstance(value, YMap):
            report.error(loc, "'policies' must be a mapping of name: {kind: ..., parameters}")
            return None
        specs: dict[str, PolicySpec] = {}
        for name, body in value.items():
            where = value.key_locs[name]
            if not isinstance(name, str) or parse_key(name) != name:
                report.error(
                    where, f"bad policy name {shown(repr(name))}", "use letters, digits, '_' and '.'"
                )
                continue
            if not isinstance(body, YMap) or not isinstance(body.get("kind"), str):
                report.error(
                    value.where(name), f"policy '{shown(name)}' needs a 'kind', e.g. {{kind: erao, ...}}"
                )
                continue
            params = {k: v for k, v in body.items() if k != "kind"}
            specs[name] = PolicySpec(
                name, body["kind"], where, body.where("kind"), params, {k: body.where(k) for k in params}
            )
        return specs

    def check(
        self, value: dict[str, PolicySpec], tree: TreeSpec, registry: Registry, report: Reporter
    ) -> None:
        """Each policy's kind is installed, and its parameters are the kind's, with valid values."""
        kinds = policy_kinds()
        for policy in value.values():
            cls = kinds.get(policy.kind)
            if cls is None:
                hint = did_you_mean(policy.kind, list(kinds)) or "installed kinds: " + ", ".join(
                    sorted(kinds)
                )
                report.error(policy.kind_loc, f"unknown policy kind '{shown(policy.kind)}'", hint)
                continue
            declared = {p.name: p for p in cls.params}
            bad = False
            for pname, param_value in policy.params.items():
                param = declared.get(pname)
                if param is None:
                    hint = (
                        did_you_mean(pname, list(declared))
                        or f"'{shown(policy.kind)}' has: {', '.join(declared) or 'none'}"
                    )
                    report.error(
                        policy.param_locs[pname],
                        f"unknown parameter '{shown(pname)}' of policy kind '{shown(policy.kind)}'",
                        hint,
                    )
                    bad = True
                    continue
                problem = param.check(param_value)
                if problem:
                    report.error(
                        policy.param_locs[pname],
                        f"bad value {describe(param_value)} for '{shown(pname)}'",
                        problem,
                    )
                    bad = True
            if not bad:  # the kind's own constraints (its __init__ raises PolicyError), located here
                try:
                    instance = cls(None, **policy.params)
                except PolicyError as exc:
                    report.error(policy.loc, f"policy '{shown(policy.name)}': {shown(str(exc), 300)}")
                    continue
                for node in _choose_nodes(tree, policy.name):  # its parameters against each node's options
                    try:
                        instance.check_options([child.label for child in node.children])
                    except PolicyError as exc:
                        where = f"{node.loc.line}" if node.loc.file == policy.loc.file else str(node.loc)
                        report.error(
                            policy.loc,
                            f"policy '{shown(policy.name)}' (chosen by the choose node at line {where}): "
                            f"{shown(str(exc), 300)}",
                        )

    def schema(self) -> dict[str, Any]:
        """Each policy a mapping with its kind and that kind's parameters."""
        return {
            "description": self.doc,
            "type": ["object", "null"],
            "additionalProperties": {
                "type": "object",
                "required": ["kind"],
                "properties": {
                    "kind": {"enum": sorted(policy_kinds()), "description": "the policy kind (hrc list)"}
                },
            },
        }

    def open(self, value: dict[str, PolicySpec] | None, setup: RunSetup) -> Session | None:
        return PolicySet(value, setup.profile_dir) if value else None


def policy_specs(tree: TreeSpec) -> dict[str, PolicySpec]:
    """The policies the tree declares, by name (empty without a ``policies:`` section)."""
    return PoliciesSection.of(tree) or {}


def _choose_nodes(tree: TreeSpec, policy: str) -> list[NodeSpec]:
    """The ``choose`` nodes of the tree and its subtrees that ask ``policy``."""
    roots = [tree.root, *(s.root for s in tree.subtrees.values())]
    return [
        node
        for root in roots
        if root is not None
        for node in root.walk()
        if node.type == "choose" and node.params.get("policy") == policy
    ]


def check_policy_named(name: object, loc: Location, tree: TreeSpec, report: Reporter) -> None:
    """A node's ``policy`` port names a policy the tree declares (``choose``, ``recover``)."""
    declared = policy_specs(tree)
    if isinstance(name, str) and name not in declared:
        hint = did_you_mean(name, list(declared)) or "declare it under 'policies:'"
        report.error(loc, f"no policy '{shown(name)}' is declared", hint)


def run_policies(runner: Runner) -> dict[str, PolicySlot]:
    """The policies of ``runner``'s last run, by name (empty before it ran or without policies)::

    runner.run(episodes=5)
    q = run_policies(runner)["adjustment"].policy.q
    """
    policies = runner.session(PolicySet)
    return policies.slots if policies is not None else {}
