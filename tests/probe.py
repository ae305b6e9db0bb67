"""A node type for tests that records its life cycle in the world's ``state``."""

from __future__ import annotations

from hrc.orchestrator import Input, Node, Output, Registry, Status


class Probe(Node):
    """Run for ``ticks`` ticks, then succeed — or fail for the first ``fail_first`` activations."""

    type_name = "probe"
    ports = (
        Input("ticks", int, 1, "ticks until it finishes", minimum=1),
        Input("fail_first", int, 0, "activations that fail before it starts succeeding", minimum=0),
        Input("raise_at", float, -1.0, "raise ValueError when ticked at this simulated time"),
        Input("interrupt_at", float, -1.0, "raise KeyboardInterrupt when ticked at this simulated time"),
        Output("draw", "a random number drawn from the episode's generator"),
    )

    def setup(self, **kwargs) -> None:
        self.activations = 0

    def log(self, what: str) -> None:
        self.world.state.setdefault("probe", []).append((round(self.now, 6), self.path, what))

    def initialise(self) -> None:
        self.activations += 1
        self.left = self.input("ticks")
        self.log("initialise")

    def update(self) -> Status:
        if abs(self.now - self.input("raise_at")) < 1e-9:
            raise ValueError("probe was told to raise")
        if abs(self.now - self.input("interrupt_at")) < 1e-9:
            raise KeyboardInterrupt
        self.left -= 1
        if self.left > 0:
            return Status.RUNNING
        self.output("draw", float(self.rng.random()))
        if self.activations <= self.input("fail_first"):
            return self.fail("probe_failed", f"activation {self.activations} fails")
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        self.log(f"terminate {new_status.name}")


def registry_with_probe() -> Registry:
    registry = Registry.default().copy()
    registry.register(Probe)
    return registry
