"""Human-robot interaction: the parts of a tree that reach a person or a learner.

The participant interface (:mod:`.participant`) and its simulated models (:mod:`.erao_participant`,
:mod:`.eirl_teacher`, with their profiles in ``profiles/``), the run's policies (:mod:`.policyset`)
and the node types that use them: ``choose`` and ``reward`` (:mod:`.learning`), ``request_part``
and ``react`` (:mod:`.participant_nodes`), ``recover`` (:mod:`.recovery`).

The behaviour-tree core does not import this package: it plugs in through the entry-point groups
a third-party package would use (``hrc_orchestrator.nodes``, ``hrc_orchestrator.participants``),
declared in ``pyproject.toml``.
"""
