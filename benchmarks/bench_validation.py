"""The cost of the validation layer (issue 16): checking 100,000 poses the way ik_batch
and evaluate_path do (finite, last row exact, rotation within 1e-9), next to the same
checks vectorised in numpy in the same run, and as a share of the ik_batch call.

Our check alone is timed by a batch whose last pose is invalid: the binding converts and
checks every pose, then raises before any IK.

Run: .venv/bin/python benchmarks/bench_validation.py
"""

from __future__ import annotations

import os

import numpy as np
import weldcpp
from common import once_us, table


def numpy_check(X: np.ndarray) -> bool:
    """The same rule in numpy (tests/test_array_properties.py's oracle, vectorised)."""
    R = X[:, :3, :3]
    orth = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(R)
    last = (X[:, 3] == [0, 0, 0, 1]).all(axis=1)
    return bool(np.isfinite(X).all() and last.all() and (orth <= 1e-9).all() and (np.abs(det - 1) <= 1e-9).all()
                and (np.abs(X[:, :3, 3]) <= 1e6).all())


def main() -> None:
    rng = np.random.default_rng(0)
    robot = weldcpp.robots.load("ur_like")
    X = robot.fk(rng.uniform(-np.pi, np.pi, (100_000, 6)))
    bad = X.copy()
    bad[-1, 0, 0] += 1e-3

    def ours_check_only():
        try:
            robot.ik_batch(bad)
        except ValueError:
            return
        raise AssertionError("the invalid last pose was accepted")

    assert numpy_check(X) and not numpy_check(bad)
    check = once_us(ours_check_only, len(X))
    full = once_us(lambda: robot.ik_batch(X), len(X))
    print(table([("check 100,000 poses (ik_batch's validation)", check, once_us(lambda: numpy_check(X), len(X)))],
                "weldcpp", "numpy"))
    print(f"\nik_batch of 100,000 poses: {full:.3f} µs per pose, of which the validation "
          f"{check:.3f} µs ({100 * check / full:.1f} %)")
    print(f"load average (1, 5, 15 min): {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
