"""A node type and a learner shipped in their own package, found through the entry-point groups."""

from hrc.orchestrator import Input, Node, Output, Status
from hrc.policies.policy import Decision, Param, Policy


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


class Alternate(Policy):
    """Alternate between the options; a positive reward makes it stay on the current one."""

    kind = "alternate"
    params = (Param("start", int, 0, "index of the first option"),)

    def __init__(self, rng=None, **config):
        super().__init__(rng, **config)
        self.index = self.config["start"]

    def act(self, observation, options):
        return Decision(options[self.index % len(options)], tuple(options), dict(observation))

    def learn(self, decision, reward, next_observation=None):
        if reward <= 0:
            self.index += 1
        return {"index": self.index}

    def state(self):
        return {"index": self.index}

    def load(self, state):
        self.index = int(state["index"])
