"""Write docs/participants.md's table of what each shipped ERAO profile can reach.

For every setting the ERAO action set can put in force (speed x drop-off x delay, 27), one
birdhouse of 8 handovers runs in the kinematic world with the robot changing nothing, and the
person's measured experiences are judged by the profile's own equations
(:func:`hrc.orchestrator.experiments.erao.reachable`). The table lists, per profile, the settings
with no negative emotion (noise aside) and the chance of one per handover with the noise::

    python docs/erao_reachable.py            # rewrites the table in docs/participants.md
    python docs/erao_reachable.py --print    # prints it instead

``hrc experiment erao`` measures the same per participant (``reachable_settings``), on any profile.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

BEGIN, END = "<!-- erao-reachable:begin -->", "<!-- erao-reachable:end -->"
SHORT = {"no_delay": "no delay", "slight_delay": "slight delay", "heavy_delay": "heavy delay"}


def name(setting: Mapping[str, Any]) -> str:
    """``stop, close, no delay``: a setting as the table shows it."""
    return ", ".join(
        SHORT.get(setting[k], setting[k]) for k in ("movement_speed", "drop_off_distance", "reaction_time")
    )


def table(reach: Mapping[str, Sequence[Mapping[str, Any]]]) -> str:
    """The markdown table of ``{profile: reachable(...)}``.

    >>> row = {"movement_speed": "stop", "drop_off_distance": "close", "reaction_time": "no_delay"}
    >>> print(table({"p": [{**row, "none_negative": True, "negative_rate": 0.0}]}).splitlines()[-1])
    | `p` | 1 of 1 | stop, close, no delay (0.000) | — | stop, close, no delay: 0.000 |
    """
    lines = [
        "| profile | settings with no negative emotion | those settings (chance of a negative emotion "
        "per handover, with the noise) | the default (default, middle, no delay) | the least negative |",
        "|---|---|---|---|---|",
    ]
    for profile, settings in reach.items():
        good = [s for s in settings if s["none_negative"]]
        bad = [s for s in settings if not s["none_negative"]]
        if len(good) > len(settings) // 2 and bad:
            listed = "all but " + "; ".join(name(s) for s in bad)
        else:
            listed = "; ".join(f"{name(s)} ({s['negative_rate']:.3f})" for s in good) or "none"
        default = [
            s
            for s in settings
            if (s["movement_speed"], s["drop_off_distance"], s["reaction_time"])
            == ("default", "middle", "no_delay")
        ]
        best = min(settings, key=lambda s: s["negative_rate"])
        at_default = f"{default[0]['negative_rate']:.3f}" if default else "—"
        lines.append(
            f"| `{profile}` | {len(good)} of {len(settings)} | {listed} | {at_default} | "
            f"{name(best)}: {best['negative_rate']:.3f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--print", action="store_true", help="print the table instead of writing it")
    parser.add_argument("--handovers", type=int, default=8, help="handovers per setting (default 8)")
    args = parser.parse_args(argv)

    from hrc.orchestrator.experiments.erao import PROFILES, reachable
    from hrc.orchestrator.hri.participant import open_participant

    reach = {p: reachable(lambda p=p: open_participant(p), args.handovers) for p in PROFILES}
    text = table(reach)
    if args.print:
        print(text)
        return 0
    doc = Path(__file__).with_name("participants.md")
    old = doc.read_text(encoding="utf-8")
    if BEGIN not in old or END not in old:
        print(f"{doc}: no {BEGIN} ... {END} markers", file=sys.stderr)
        return 2
    head, rest = old.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    doc.write_text(f"{head}{BEGIN}\n{text}\n{END}{tail}", encoding="utf-8")
    print(f"wrote the table into {doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
