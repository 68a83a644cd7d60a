"""Seam.part (issue 29: a seam cut where a third part fills its corner): the part from s0 to
s1 is the same curve, points, travel and normals, as the whole seam between s0 and s1."""

from __future__ import annotations

import numpy as np
import pytest
from weldcpp.seams import Arc, Line, Seam, SeamError

# Case 3's chain round a rib's end: a side, a half circle, the other side.
CHAIN = Seam("1", (Line([0.01, -0.25, 0], [0.01, -0.49, 0], [0, 0, 1], [1, 0, 0]),
                   Arc([0, -0.49, 0], [0, 0, 1], [0.01, -0.49, 0], -np.pi, [0, 0, 1], [1, 0, 0], contour=True),
                   Line([-0.01, -0.49, 0], [-0.01, -0.25, 0], [0, 0, 1], [-1, 0, 0])))


@pytest.mark.parametrize("s0, s1", [(0.0, CHAIN.length), (0.1, 0.2), (0.2, 0.25), (0.24, 0.2414), (0.245, 0.5),
                                    (0.3, CHAIN.length)])
def test_a_part_is_the_same_curve(s0, s1):
    part = CHAIN.part(s0, s1)
    assert part.length == pytest.approx(s1 - s0, abs=1e-12)
    for u in np.linspace(0.0, s1 - s0, 17):
        for mine, whole in zip(part.at(u), CHAIN.at(s0 + u)):
            np.testing.assert_allclose(mine, whole, atol=1e-12)
    # the contour flag goes with the arc's part
    assert [seg.contour for seg in part.segments] == [
        seg.contour for seg, start in zip(CHAIN.segments, CHAIN.starts)
        if min(s1, start + seg.length) - max(s0, start) > 1e-6]


@pytest.mark.parametrize("s0, s1", [(-0.1, 0.2), (0.2, 0.2), (0.3, 0.1), (0.0, CHAIN.length + 0.01)])
def test_no_part_outside_the_seam(s0, s1):
    with pytest.raises(SeamError, match="no part"):
        CHAIN.part(s0, s1)
