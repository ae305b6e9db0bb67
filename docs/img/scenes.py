"""Render one frame of every shipped scene, its robot at work, into ``docs/img/scene_NAME.png``.

    MUJOCO_GL=egl python docs/img/scenes.py            # all scenes, about a minute on 2 cores
    MUJOCO_GL=egl python docs/img/scenes.py jenga      # one

Each frame is the last of a video of the scene's shipped tree (``hrc run TREE --video``) stopped
by ``--time-limit`` at a moment chosen below (the robot handing a part over, stacking, pointing),
at the default video size (640x480) and quality, so that it shows what a user's video shows.
The coloured balls are seen by ``teacher_view``, the camera from the teacher's chair, where the
iCub's face must be readable. Needs the ``video`` extra (imageio).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import imageio.v2 as imageio
from PIL import Image

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

#: scene: (shipped tree, simulated seconds to stop at, camera)
SHOTS = {
    "workcell_demo": ("pick_and_handover", 6.0, "overview"),
    "birdhouse": ("birdhouse_handover", 60.0, "overview"),
    "box_assembly": ("box_assembly", 18.0, "overview"),
    "jenga": ("jenga_tower", 60.0, "overview"),
    "lettered_blocks": ("letter_assembly", 40.0, "overview"),
    "coloured_balls": ("pointing_sequence", 15.0, "teacher_view"),
}


def shoot(scene: str) -> Path:
    tree, seconds, camera = SHOTS[scene]
    out = HERE / f"scene_{scene}.png"
    with tempfile.TemporaryDirectory() as tmp:
        video = Path(tmp) / "shot.mp4"
        command = [sys.executable, "-m", "hrc", "run", str(ROOT / "trees" / f"{tree}.yaml"), "--quiet"]
        command += ["--video", str(video), "--video-fps", "5", "--camera", camera]
        command += ["--time-limit", str(seconds)]
        subprocess.run(command, cwd=ROOT, check=False, capture_output=True)  # stopped by the limit
        if not video.is_file():
            raise SystemExit(f"{scene}: no video was written by {' '.join(command)}")
        reader = imageio.get_reader(str(video))
        frame = reader.get_data(reader.count_frames() - 1)
        reader.close()
    Image.fromarray(frame).quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(out, optimize=True)
    return out


def main(names: list[str]) -> None:
    for scene in names or list(SHOTS):
        print(shoot(scene))


if __name__ == "__main__":
    main(sys.argv[1:])
