"""A node type shipped in its own package and found through the ``hrc_orchestrator.nodes`` entry point."""

from orchestrator import Input, Node, Output, Status


class Beep(Node):
    """Beep ``times`` times, one beep per tick, then write how many beeps were made."""

    type_name = "beep"
    ports = (
        Input("times", int, 1, "how many beeps", minimum=1),
        Output("count", "the key that receives the number of beeps"),
    )

    def initialise(self) -> None:
        self.beeps = 0

    def update(self) -> Status:
        self.beeps += 1
        self.feedback_message = f"beep {self.beeps}"
        if self.beeps < self.input("times"):
            return Status.RUNNING
        self.output("count", self.beeps)
        return Status.SUCCESS
