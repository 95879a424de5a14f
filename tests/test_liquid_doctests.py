"""The runnable examples in the liquid modules' docstrings stay true (STYLE.md 8)."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "sloshshaper.liquid.analytic",
    "sloshshaper.liquid.api",
    "sloshshaper.liquid.fe",
    "sloshshaper.liquid.modes",
    "sloshshaper.liquid.tank",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
