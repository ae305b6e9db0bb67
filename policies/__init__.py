"""Policies: the learners (and baselines) that ``choose`` nodes ask which branch runs.

One module per learner; :mod:`hrc.policies.policy` is the interface, :mod:`hrc.policies.store` the
persistence, :mod:`hrc.policies.registry` the kinds by name (entry-point group
``hrc_orchestrator.policies``). Nothing here knows MuJoCo or the skills.
"""

from .policy import Decision, Param, Policy, PolicyError

__all__ = ["Decision", "Param", "Policy", "PolicyError"]
