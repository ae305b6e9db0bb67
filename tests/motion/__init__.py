"""Use cases of the motion stack (skills.motion).

A package, so that its conftest does not shadow tests/conftest.py (``from conftest import DATA``).
"""
