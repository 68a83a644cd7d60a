"""The viewer's colours: one per verdict of a seam sample (green feasible, a colour per failing
rule: spec/robots.md's rule 0, joint limits, and spec/welding.md's rules 1-5) and one per
robot link, so that a user (and the browser tests) can tell the bodies apart."""

from __future__ import annotations

from ..evaluation import RULES

# A sample's verdict: "feasible" or the first failing rule in the order weldcpp.evaluation
# reports a first failure (joint limit, reach, collision, singularity, speed, torque).
VERDICTS = ("feasible", *RULES)
VERDICT_COLOURS = {
    "feasible": (30, 170, 60),
    "joint limit": (40, 60, 200),  # blue (hue 234 deg): far from the reds and from the highlight
    "reach": (120, 0, 0),
    "collision": (235, 20, 20),
    "singularity": (200, 0, 150),
    "speed": (255, 120, 0),
    "torque": (160, 40, 90),
}
VERDICT_TEXT = {
    "feasible": "feasible",
    "joint limit": "joint outside its position limits",
    "reach": "out of reach or branch change",
    "collision": "collision (closer than 0.01 m)",
    "singularity": "within 6 deg of a singularity",
    "speed": "joint speed over its limit",
    "torque": "torque over its limit",
}

# Per link of the bundled robots (urdf/*.urdf); other links get FALLBACK. The upper arm
# (link2) is a saturated yellow that nothing else in the scene has: the browser tests look
# for it on the screenshots.
LINK_COLOURS = {
    "base_link": (90, 90, 100),
    "link1": (70, 110, 200),
    "link2": (240, 200, 0),
    "link3": (0, 170, 170),
    "link4": (120, 80, 200),
    "link5": (230, 120, 40),
    "link6": (60, 60, 70),
    "hose_package": (40, 40, 40),
    "torch": (180, 110, 50),
    "nozzle": (200, 170, 120),
    "camera": (20, 90, 255),
}
FALLBACK = (150, 150, 150)
# The two bodies of a collision, at the current sample: a bright chartreuse, the hue (90 deg)
# farthest from every link and verdict colour (link2's yellow is 40 deg away, the feasible
# green 43 deg); magenta was 15 deg from the singularity colour of the seam.
HIGHLIGHT = (128, 255, 0)
SCENE_COLOUR = (175, 175, 185)
WORKPIECE_COLOUR = (140, 150, 175)
# `weldcpp view --seams` (issue 29): the STEP's parts grey and see-through, so that a seam in
# a corner shows through the plates; a candidate seam blue where its corner faces free space,
# orange where it is closed (no torch gets in), and the picked ones in the highlight colour.
PART_COLOUR, PART_OPACITY = (160, 160, 165), 0.35
SEAM_OPEN, SEAM_CLOSED, SEAM_PICKED = (20, 110, 255), (235, 120, 0), HIGHLIGHT


def link_colour(name: str) -> tuple[int, int, int]:
    return LINK_COLOURS.get(name, FALLBACK)


def hex_colour(rgb) -> str:
    r, g, b = (int(c) for c in rgb)
    return f"#{r:02x}{g:02x}{b:02x}"


def legend_html() -> str:
    """The seam colours as an HTML list (GUI panel and exported page)."""
    items = "".join(f'<div><span style="display:inline-block;width:12px;height:12px;margin-right:6px;'
                    f'background:{hex_colour(VERDICT_COLOURS[v])}"></span>{VERDICT_TEXT[v]}</div>'
                    for v in VERDICTS)
    return f'<div style="font-size:12px;line-height:1.5">{items}</div>'


__all__ = ["HIGHLIGHT", "LINK_COLOURS", "PART_COLOUR", "PART_OPACITY", "SEAM_CLOSED", "SEAM_OPEN", "SEAM_PICKED",
           "VERDICTS", "VERDICT_COLOURS", "VERDICT_TEXT", "hex_colour", "legend_html", "link_colour"]
