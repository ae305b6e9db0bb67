"""Teaching by demonstration (TLPC, paper 001): the person shows orderings, the robot's policy
takes them and pre-trains, and the person accepts or rejects what the robot then fetches.

Participant nodes (the person):

- ``person_demonstrates``: the next ordering they demonstrate, as letters (fails ``no_request``
  once they have shown all);
- ``person_begins``: a new collaboration; the letters they put down themselves first;
- ``person_done``: whether their ordering is complete, as they see their workspace;
- ``person_verdict``: whether they accept the part the robot handed them (their next letter),
  and the reward that is.

Policy nodes (the robot's learner, a kind that learns from demonstrations: ``dqfd``,
``state_machine``):

- ``demonstrations``: how many orderings the policy has been shown (0: teach it);
- ``demonstrate``: show it a sequence read from the scene;
- ``pretrain``: its learning phase (the simulated environment, then pre-training steps).

::

    - person_demonstrates: {ordering: word}
    - demonstrate: {policy: next_part, sequence: "{seq}"}
    - pretrain: {policy: next_part, steps: 1000}
    - person_verdict: {sequence: "{seq}", letter: "{fetched}", accepted: accepted, reward: verdict}

The episode's record keeps the ground truth the experiments judge by: ``demonstrations`` (what
was shown), ``head_starts`` and ``verdicts`` (each fetch: the sequence, the letter fetched, the
letter wanted, accepted or not, and whether it was the first fetch in that state).
"""

from __future__ import annotations

from typing import Any

from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.policies.policy import LearnsFromDemonstrations
from hrc.policies.registry import policy_kinds

from ..node import Node, PortError
from ..ports import Input, Output
from ..section import Reporter
from ..spec import NodeSpec, TreeSpec
from .participant_nodes import participant_of
from .policyset import POLICIES, PolicySlot, ask_policy, check_policy_named, policy_specs


def _letters(value: Any, path: str, port: str) -> list[str]:
    if not isinstance(value, list | tuple) or not all(isinstance(x, str) for x in value):
        raise PortError(f"{path}: '{port}' must be a list of letters, got {value!r}")
    return list(value)


class PersonDemonstrates(Node):
    """The person's next demonstrated ordering (its letters); fails ``no_request`` when none is left."""

    type_name = "person_demonstrates"
    ports = (Output("ordering", "the key that receives the ordering's letters, in order"),)

    def update(self) -> Status:
        word = participant_of(self).demonstration()
        if not word:
            return self.fail(FailureReason.NO_REQUEST, "the person has no more orderings to demonstrate")
        self.output("ordering", list(word))
        self.context.emit({"event": "participant", "action": "demonstrate", "ordering": "".join(word)})
        self.context.record.setdefault("demonstrations", []).append("".join(word))
        self.feedback_message = f"demonstrates {''.join(word)}"
        return Status.SUCCESS


class PersonBegins(Node):
    """A new collaboration: ``head_start`` receives the letters the person puts down first."""

    type_name = "person_begins"
    ports = (Output("head_start", "the key that receives the letters they put down themselves"),)

    def update(self) -> Status:
        head = list(participant_of(self).head_start())
        self.output("head_start", head)
        self.context.emit({"event": "participant", "action": "begin", "head_start": "".join(head)})
        self.context.record.setdefault("head_starts", []).append({"letters": "".join(head), "t": self.now})
        self.feedback_message = f"starts with {''.join(head) or 'nothing'}"
        return Status.SUCCESS


class PersonDone(Node):
    """Whether the person's ordering is complete, given the letters in their workspace."""

    type_name = "person_done"
    ports = (
        Input("sequence", list, doc="the letters in the person's workspace, in order"),
        Output("done", "the key that receives true once their ordering is complete"),
    )

    def update(self) -> Status:
        sequence = _letters(self.input("sequence"), self.path, "sequence")
        done = participant_of(self).wants_next(sequence) is None
        self.output("done", done)
        completed = self.context.record.setdefault("completed", [])
        if done and not completed:  # said once, when they first see it complete
            self.context.emit({"event": "participant", "action": "complete", "sequence": "".join(sequence)})
            completed.append({"sequence": "".join(sequence), "t": self.now})
        self.feedback_message = "complete" if done else "not complete"
        return Status.SUCCESS


class PersonVerdict(Node):
    """The person accepts the part the robot fetched when its letter is the one they want next
    after ``sequence``, else rejects it; ``reward`` receives ``accept_reward`` or ``reject_reward``.
    A fetch that put nothing in their hand (``handed`` null: the pick or the handover failed)
    counts as rejected."""

    type_name = "person_verdict"
    ports = (
        Input("sequence", list, doc="the letters in their workspace before the fetch"),
        Input("letter", str, doc="the letter of the part the robot chose to fetch"),
        Input("handed", object, None, "the part in their hand after the fetch (null: nothing reached them)"),
        Input("accept_reward", float, 1.0, "the reward of an accepted part"),
        Input("reject_reward", float, -1.0, "the reward of a rejected part"),
        Output("accepted", "the key that receives true (accepted) or false (rejected)"),
        Output("reward", "the key that receives the reward"),
    )

    def update(self) -> Status:
        sequence = _letters(self.input("sequence"), self.path, "sequence")
        letter = self.input("letter")
        person = participant_of(self)
        wanted = person.wants_next(sequence)
        failed = self.input("handed") is None
        accepted = not failed and wanted is not None and bool(person.accept(letter, wanted))
        verdicts = self.context.record.setdefault("verdicts", [])
        first = not verdicts or verdicts[-1]["sequence"] != "".join(sequence) or verdicts[-1]["accepted"]
        verdicts.append(
            {
                "sequence": "".join(sequence),
                "letter": letter,
                "wanted": wanted,
                "accepted": accepted,
                "first": first,
                "failed": failed,
                "t": self.now,
            }
        )
        reward = self.input("accept_reward") if accepted else self.input("reject_reward")
        self.output("accepted", accepted)
        self.output("reward", float(reward))
        action = "nothing_handed" if failed else "accept" if accepted else "reject"
        self.context.emit({"event": "participant", "action": action, "letter": letter})
        self.feedback_message = f"{action} {letter}"
        return Status.SUCCESS


# -- the policy's side ---------------------------------------------------------------------------


def _check_demonstrable(spec: NodeSpec, tree: TreeSpec, report: Reporter) -> None:
    """The node names a declared policy of a kind that learns from demonstrations, asked by a ``choose``."""

    name = spec.params.get("policy")
    loc = spec.param_locs.get("policy", spec.loc)
    check_policy_named(name, loc, tree, report)
    declared = policy_specs(tree)
    if not isinstance(name, str) or name not in declared:
        return
    kind = declared[name].kind
    cls = policy_kinds().get(kind)
    if cls is not None and not all(
        callable(getattr(cls, m, None)) for m in ("demonstrate", "demonstrations", "simulate", "pretrain")
    ):
        report.error(
            loc,
            f"policy '{name}' is of kind '{kind}', which does not learn from demonstrations",
            "give it a kind that does (dqfd, state_machine)",
        )
    roots = [tree.root, *(s.root for s in tree.subtrees.values())]
    if not any(
        n.type == "choose" and n.params.get("policy") == name
        for root in roots
        if root is not None
        for n in root.walk()
    ):
        report.error(
            loc,
            f"no 'choose' node asks policy '{name}'",
            "its options are the branches of a choose node: add one with 'policy: " + name + "'",
        )


class _PolicyNode(Node):
    check_tree = staticmethod(_check_demonstrable)

    def slot(self) -> tuple[PolicySlot, LearnsFromDemonstrations]:
        name = self.input("policy")
        slot = (self.context.get(POLICIES) or {}).get(name)
        if slot is None:
            raise PortError(f"{self.path}: no policy '{name}' in this run")
        policy = slot.policy
        if not isinstance(policy, LearnsFromDemonstrations):
            raise PortError(f"{self.path}: policy '{name}' does not learn from demonstrations")
        return slot, policy


class Demonstrations(_PolicyNode):
    """How many orderings the policy has been shown (0: it has not been taught yet)."""

    type_name = "demonstrations"
    ports = (
        Input("policy", str, doc="the policy (declared under 'policies:')", static=True),
        Output("count", "the key that receives the number of orderings it has been shown"),
    )

    def update(self) -> Status:
        slot, policy = self.slot()
        self.output("count", ask_policy(self, slot, "the count of its demonstrations", policy.demonstrations))
        return Status.SUCCESS


class Demonstrate(_PolicyNode):
    """Show the policy one demonstrated sequence (the options are its ``choose`` node's branches)."""

    type_name = "demonstrate"
    ports = (
        Input("policy", str, doc="the policy (declared under 'policies:')", static=True),
        Input("sequence", list, doc="the demonstrated sequence, read from the scene"),
    )

    def update(self) -> Status:
        slot, policy = self.slot()
        sequence = _letters(self.input("sequence"), self.path, "sequence")
        if not slot.options:
            raise PortError(f"{self.path}: no 'choose' node of policy '{slot.name}' in this tree")
        shown_as = f"the demonstration {''.join(sequence)!r}"
        transitions = ask_policy(self, slot, shown_as, policy.demonstrate, sequence, slot.options)
        self.context.emit(
            {
                "event": "demonstration",
                "policy": slot.name,
                "sequence": "".join(sequence),
                "transitions": transitions,
            }
        )
        self.feedback_message = f"shown {''.join(sequence)}"
        return Status.SUCCESS


class Pretrain(_PolicyNode):
    """The policy's learning phase: exploring the demonstrations' states in the simulated
    environment (``simulate``), then ``steps`` pre-training steps. Takes no simulated time."""

    type_name = "pretrain"
    ports = (
        Input("policy", str, doc="the policy (declared under 'policies:')", static=True),
        Input("steps", int, 1000, "pre-training steps", minimum=0),
        Input("simulate", bool, True, "first explore the demonstrated states (the simulated environment)"),
    )

    def update(self) -> Status:
        slot, policy = self.slot()
        if ask_policy(self, slot, "the count of its demonstrations", policy.demonstrations) == 0:
            return self.fail(FailureReason.NO_REQUEST, f"policy '{slot.name}' has no demonstrations")
        simulate = self.input("simulate")
        simulated = ask_policy(self, slot, "the simulated exploration", policy.simulate) if simulate else 0
        steps = int(self.input("steps"))
        losses = ask_policy(self, slot, f"the pre-training of {steps} steps", policy.pretrain, steps)
        event: dict[str, Any] = {"event": "pretrain", "policy": slot.name, "steps": len(losses)}
        event["simulated"] = simulated
        if losses:
            event["loss_first"], event["loss_last"] = float(losses[0]), float(losses[-1])
        self.context.emit(event)
        self.feedback_message = f"pre-trained {len(losses)} steps"
        return Status.SUCCESS
