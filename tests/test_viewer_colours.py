"""The viewer's colours tell its bodies apart (issue 13): the collision highlight has a hue
of its own, far from every link colour and every seam verdict colour (the browser tests,
and a user, find a body by its hue, as shading changes its brightness)."""

from __future__ import annotations

import colorsys

from weldcpp.viewer import colours

MIN_HUE_GAP_DEG = 35.0  # the browser tests match a hue within 12 deg; well clear of that
GREY_SAT = 0.25  # below this saturation a colour reads as a grey, whatever its hue


def hsv(rgb) -> tuple[float, float, float]:
    h, s, v = colorsys.rgb_to_hsv(*(c / 255 for c in rgb))
    return 360.0 * h, s, v


def hue_gap(a: float, b: float) -> float:
    d = abs(a - b) % 360.0
    return min(d, 360.0 - d)


def test_the_highlight_clashes_with_no_link_and_no_verdict_colour():
    h, s, v = hsv(colours.HIGHLIGHT)
    assert s > 0.8 and v > 0.9, "the highlight must be a bright, saturated colour, unlike the greys"
    others = {**{f"link {k}": c for k, c in colours.LINK_COLOURS.items()},
              **{f"verdict {k}": c for k, c in colours.VERDICT_COLOURS.items()},
              "fallback": colours.FALLBACK, "scene": colours.SCENE_COLOUR, "workpiece": colours.WORKPIECE_COLOUR}
    for name, rgb in others.items():
        oh, os_, _ = hsv(rgb)
        if os_ >= GREY_SAT:
            assert hue_gap(h, oh) >= MIN_HUE_GAP_DEG, f"the highlight's hue is {hue_gap(h, oh):.0f} deg from {name}"
