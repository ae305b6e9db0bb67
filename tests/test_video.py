"""Video of a run: the settings and their checks, the renderer, and the mp4 that ``--video`` writes."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from hrc.errors import VideoError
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
