"""BehaviorTree.CPP v4 XML: reading it (:mod:`.reader`, on the located XML of :mod:`.located`),
writing it (:mod:`.writer`), the values both read and write (:mod:`.values`: port texts, Script
literals, LoopNode queues) and the naming and value rules both follow (:mod:`.rules`).

Most code reaches these through :func:`hrc.orchestrator.load_tree` (which reads ``.xml`` files)
and :func:`hrc.orchestrator.export.to_btcpp`; this package holds nothing itself, so that the tree
core can import the rules without loading the reader and writer.
"""
