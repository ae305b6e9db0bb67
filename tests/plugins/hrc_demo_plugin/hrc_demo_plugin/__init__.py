"""A node type, a learner and a tree-file section shipped in their own package, found through the
entry-point groups."""

from hrc.orchestrator import Input, Node, Output, Status
from hrc.orchestrator.section import Section, Session
from hrc.policies import Decision, Param, Policy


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


class Greet(Session):
    """Puts the greeting into every episode's entry of the report."""

    def __init__(self, text):
        self.text = text

    def start_episode(self, context, seed):
        context.record["greeting"] = self.text


class GreetingSection(Section):
    """``greeting: TEXT``: what the robot says as each episode starts."""

    key = "greeting"
    doc = "what the robot says as each episode starts"

    def read(self, value, loc, tree, report):
        if not isinstance(value, str):
            report.error(loc, f"'greeting' must be text, got {value!r}")
            return None
        return value

    def schema(self):
        return {"description": self.doc, "type": "string"}

    def open(self, value, setup):
        return Greet(value) if value else None
