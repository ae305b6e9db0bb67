"""Where the wrong signs of a transparency run's rewards come from, read from its kept units.

For each condition of ``hrc experiment transparency --out DIR``: the share of actions whose
reward has the wrong sign, how many of those were right actions (punished) and wrong ones
(rewarded), by movement, and how many of them the teacher answered the right way (a reading of
50 or more in the action's direction) only after the reward's window had ended (Eq. 10's window
is the whole action; the proposed one ends half-way from the anticipatory signal to the end)::

    python docs/calibration/transparency_wrong_signs.py DIR
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from hrc.orchestrator.experiments import transparency as tr
from hrc.orchestrator.experiments.units import decode


def main() -> None:
    folder = Path(sys.argv[1]) / "units"
    for condition in tr.CONDITIONS:
        actions = []
        for f in sorted(folder.glob(f"*-{condition}.json")):
            run = decode(json.loads(f.read_text())["result"])
            actions += [a for e in run["epochs"] for a in e["actions"]]
        wrong = [a for a in actions if (a["reward"] > 0) != a["right"]]
        late = 0
        for a in wrong:
            n = len(a["readings"])
            if condition.startswith("transparent_anticipatory"):
                start = a["gaze_s"] or 0.0
                end = round((start + (n / tr.RATE_HZ - start) / 2) * tr.RATE_HZ)
            else:
                end = n
            sign = 1.0 if a["right"] else -1.0
            first = next((k for k, v in enumerate(a["readings"]) if v * sign >= 50.0), None)
            late += first is None or first > end
        by = {}
        for kind in ("certain", "uncertain") if condition != "mechanical" else ():
            mine = [a for a in actions if a["movement"] == kind]
            by[kind] = f"{sum(1 for a in mine if (a['reward'] > 0) != a['right'])}/{len(mine)}"
        print(
            f"{condition}: {len(wrong)}/{len(actions)} wrong signs ({len(wrong) / len(actions):.3f}); "
            f"right actions punished {sum(a['right'] for a in wrong)}, wrong ones rewarded "
            f"{sum(not a['right'] for a in wrong)}; by movement {by or '-'}; answered only after the "
            f"window {late}/{len(wrong)}"
        )


if __name__ == "__main__":
    main()
