"""Video of a run: the settings and their checks, the renderer, and the mp4 that ``--video`` writes."""

from __future__ import annotations

import subprocess
import sys

import mujoco
import numpy as np
import pytest

from hrc.errors import VideoError
from hrc.orchestrator.cli import main
from hrc.orchestrator.world import VIDEO_QUALITIES
from hrc.scenes.video import QUALITIES, FrameRenderer, RenderQuality, VideoSettings
from hrc.scenes.world import MujocoWorld


def test_the_named_qualities_are_the_protocols():
    assert tuple(QUALITIES) == VIDEO_QUALITIES
    assert not QUALITIES["fast"].shadows and QUALITIES["default"].shadows
    assert QUALITIES["high"].samples > QUALITIES["default"].samples


@pytest.mark.parametrize(
    "options, message",
    [
        ({"width": 641}, "video width must be even (H.264 halves the colour planes), got 641"),
        ({"height": 8}, "video height must be a whole number from 16 to 4096, got 8"),
        ({"width": 640.0}, "video width must be a whole number from 16 to 4096, got 640.0"),
        ({"fps": 0}, "video fps must be a whole number from 1 to 240, got 0"),
        ({"fps": True}, "video fps must be a whole number from 1 to 240, got True"),
        ({"quality": "ultra"}, "unknown video quality 'ultra' (qualities: fast, default, high)"),
        ({"encoder_preset": "placebo"}, "unknown encoder preset 'placebo'"),
    ],
)
def test_bad_video_settings_are_refused_naming_the_value(options, message):
    with pytest.raises(VideoError) as caught:
        VideoSettings(**options)
    assert message in str(caught.value)


def test_bad_render_settings_are_refused_naming_the_value():
    with pytest.raises(VideoError, match="shadow_size must be a whole number from 64 to 8192, got 10"):
        RenderQuality(shadow_size=10)
    with pytest.raises(VideoError, match="samples must be one of 0, 2, 4, 8, got 3"):
        RenderQuality(samples=3)


def test_the_renderer_draws_upright_frames_and_leaves_the_models_settings_alone():
    world = MujocoWorld("workcell_demo")
    m = world.model
    before = (
        m.vis.quality.shadowsize,
        m.vis.quality.offsamples,
        m.vis.global_.offwidth,
        m.vis.global_.offheight,
    )
    frames = {}
    for name in ("fast", "default"):
        renderer = FrameRenderer(m, 160, 120, QUALITIES[name], camera="overview")
        try:
            frames[name] = renderer.render(world.data).copy()
        finally:
            renderer.close()
    world.close()
    after = (
        m.vis.quality.shadowsize,
        m.vis.quality.offsamples,
        m.vis.global_.offwidth,
        m.vis.global_.offheight,
    )
    assert after == before == (4096, 4, 1280, 960)
    fast, shaded = frames["fast"].astype(int), frames["default"].astype(int)
    assert fast.shape == (120, 160, 3)
    # upright: the overview camera sees the blue sky at the top, the grey floor and the table below
    blueness = fast[..., 2] - fast[..., 0]
    assert blueness[:10].mean() > blueness[-10:].mean() + 15
    # the default quality's shadows darken some of what the fast one draws lit, and nothing else
    darker = (fast - shaded).sum(axis=2)
    assert (darker > 30).mean() > 0.005
    assert (darker < -30).mean() < 0.001


def test_the_renderer_without_the_named_camera_uses_the_free_camera():
    world = MujocoWorld("workcell_demo")
    renderer = FrameRenderer(world.model, 64, 48, QUALITIES["fast"], camera=-1)
    try:
        assert renderer.camera.type == mujoco.mjtCamera.mjCAMERA_FREE
        assert float(np.asarray(renderer.render(world.data)).std()) > 5
    finally:
        renderer.close()
        world.close()


def _probe(path) -> tuple[int, int, int, float]:
    """Frames, width, height and frame rate of an mp4, decoded in a process of its own."""
    probe = (
        "import sys, imageio.v2 as io; r = io.get_reader(sys.argv[1], format='FFMPEG');"
        "fs = [f for f in r]; print(len(fs), fs[0].shape[1], fs[0].shape[0], r.get_meta_data()['fps'])"
    )
    out = subprocess.run([sys.executable, "-c", probe, str(path)], capture_output=True, text=True, check=True)
    frames, width, height, fps = out.stdout.split()
    return int(frames), int(width), int(height), float(fps)


def test_video_options_give_the_asked_size_rate_and_frames(capsys, tmp_path):
    tree = tmp_path / "wait.yaml"
    tree.write_text("version: 1\nscene: workcell_demo\nroot:\n  wait: {seconds: 1.5}\n")
    video = tmp_path / "wait.mp4"
    argv = ["run", str(tree), "--video", str(video), "--video-size", "320x240", "--video-fps", "12"]
    code = main([*argv, "--video-quality", "fast", "--physics", "kinematic"])
    out, err = capsys.readouterr()
    assert code == 0, err
    # a frame at t = 0 and one every 1/12 s of the 1.5 s simulated: 1 + 1.5 * 12
    assert f"video {video}: 19 frames, 320x240 at 12 fps, fast quality" in out
    assert _probe(video) == (19, 320, 240, 12.0)
    assert err == ""  # stderr is no terminal here: no progress bar


@pytest.mark.parametrize(
    "args, message",
    [
        (
            ["--video-size", "641x480"],
            "argument --video-size: expected even sides from 16 to 4096 pixels, got 641x480",
        ),
        (
            ["--video-size", "640*480"],
            "argument --video-size: expected WIDTHxHEIGHT in pixels like 640x480, got '640*480'",
        ),
        (["--video-size", "8192x4096"], "expected even sides from 16 to 4096 pixels, got 8192x4096"),
        (["--video-fps", "0"], "argument --video-fps: expected a number >= 1, got 0"),
        (["--video-fps", "1000"], "argument --video-fps: expected at most 240 frames a second, got 1000"),
        (["--video-fps", "2.5"], "argument --video-fps: expected a whole number, got '2.5'"),
        (["--video-quality", "ultra"], "argument --video-quality: invalid choice: 'ultra'"),
    ],
)
def test_bad_video_option_values_exit_2_naming_the_value(capsys, tmp_path, args, message):
    try:
        code = main(["run", "--video", str(tmp_path / "x.mp4"), *args])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
    assert not (tmp_path / "x.mp4").exists()


@pytest.mark.parametrize(
    "flag, value", [("--video-size", "320x240"), ("--video-fps", "10"), ("--video-quality", "fast")]
)
def test_a_video_setting_without_a_video_exits_2(capsys, flag, value):
    code = main(["run", flag, value])
    err = capsys.readouterr().err
    assert code == 2 and f"{flag} is a setting of a --video; give --video FILE.mp4 too" in err


def test_a_control_period_longer_than_a_frame_keeps_the_videos_clock(capsys, tmp_path):
    tree = tmp_path / "wait.yaml"
    tree.write_text("version: 1\nscene: workcell_demo\nroot:\n  wait: {seconds: 1.0}\n")
    video = tmp_path / "slow.mp4"
    argv = ["run", str(tree), "--period", "0.1", "--physics", "kinematic", "--video", str(video)]
    code = main([*argv, "--video-size", "64x48", "--video-quality", "fast"])
    out, err = capsys.readouterr()
    assert code == 0, err
    # ticks 0.1 s apart, frames 1/30 s apart: each tick's frame stands for the frames it passed
    assert f"video {video}: 31 frames, 64x48 at 30 fps" in out
    assert _probe(video) == (31, 64, 48, 30.0)
