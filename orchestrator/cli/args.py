"""The value types of the ``hrc`` options: each turns the text of an option into its value, or
refuses it with the message argparse prints after ``hrc: error: argument --NAME:``::

    p.add_argument("--seed", type=seed, default=0)     # hrc run --seed -1: expected a seed from 0 ...
    period("0.02") == 0.02
    video_size("1280x720") == (1280, 720)

Only the standard library and :mod:`hrc.errors`: the parser is built before any command runs.
"""

from __future__ import annotations

import argparse

from hrc.errors import shown


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {shown(repr(text))}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a number >= 1, got {value}")
    return value


def whole_number(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {shown(repr(text))}") from None


MAX_SEED = 2**63 - 1
MAX_EPISODES = 1_000_000
MAX_TIME_LIMIT_S = 1e9  # simulated seconds (about 30 years): refuses 1e300, not a long run
MIN_PERIOD_S, MAX_PERIOD_S = 0.001, 1.0


def seed(text: str) -> int:
    value = whole_number(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"expected a seed from 0 to 2**63-1, got {shown(text)}")
    return value


def episodes(text: str) -> int:
    value = positive_int(text)
    if value > MAX_EPISODES:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_EPISODES} episodes, got {value}")
    return value


def time_limit(text: str) -> float:
    value = positive_float(text)
    if value > MAX_TIME_LIMIT_S:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_TIME_LIMIT_S:g} seconds, got {shown(text)}")
    return value


def period(text: str) -> float:
    """The control period: 1 ms to 1 s (a smaller one would make a run of a few seconds tick for
    hours; a larger one makes control meaningless)."""
    value = positive_float(text)
    if not MIN_PERIOD_S <= value <= MAX_PERIOD_S:
        raise argparse.ArgumentTypeError(
            f"expected a period from {MIN_PERIOD_S:g} to {MAX_PERIOD_S:g} seconds, got {shown(text)}"
        )
    return value


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {shown(repr(text))}") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {shown(repr(text))}")
    return value


MIN_VIDEO_SIDE, MAX_VIDEO_SIDE, MAX_VIDEO_FPS = 16, 4096, 240  # as hrc.scenes.video checks them


def video_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, both even (H.264 in yuv420p halves the colour planes)."""
    width, sep, height = text.lower().partition("x")
    if not sep or not width.isdigit() or not height.isdigit():
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT in pixels like 640x480, got {shown(repr(text))}"
        )
    size = int(width), int(height)
    if not all(MIN_VIDEO_SIDE <= side <= MAX_VIDEO_SIDE and side % 2 == 0 for side in size):
        raise argparse.ArgumentTypeError(
            f"expected even sides from {MIN_VIDEO_SIDE} to {MAX_VIDEO_SIDE} pixels, got {shown(text)}"
        )
    return size


def video_fps(text: str) -> int:
    value = positive_int(text)
    if value > MAX_VIDEO_FPS:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_VIDEO_FPS} frames a second, got {value}")
    return value


def port(text: str) -> int:
    value = whole_number(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"expected a port from 0 (any free port) to 65535, got {value}")
    return value


def speed(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {shown(repr(text))}") from None
    if not 0.01 <= value <= 1000:
        raise argparse.ArgumentTypeError(
            f"expected a speed from 0.01 to 1000 (1: real time), got {shown(text)}"
        )
    return value
