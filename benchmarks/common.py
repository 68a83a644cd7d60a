"""Timing helpers shared by the benchmarks: best-of-N wall time per call, in µs."""

from __future__ import annotations

import time


def per_call_us(f, calls: int, repeats: int = 5) -> float:
    """Best of `repeats` runs of `calls` calls of f(), in µs per call."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            f()
        best = min(best, time.perf_counter() - t0)
    return best / calls * 1e6


def once_us(f, items: int, repeats: int = 5) -> float:
    """Best of `repeats` runs of one call f() that handles `items` items, in µs per item."""
    return best_s(f, repeats) / items * 1e6


def best_s(f, repeats: int, clock=time.perf_counter) -> float:
    """The best of `repeats` calls of f(), in s of `clock` (time.process_time: CPU time)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = clock()
        f()
        best = min(best, clock() - t0)
    return best


def table(rows: list[tuple[str, float, float]], ours: str, peer: str) -> str:
    lines = [f"| what | {ours} µs | {peer} µs | ratio ({peer} / {ours}) |", "|---|---|---|---|"]
    for what, a, b in rows:
        lines.append(f"| {what} | {a:.3f} | {b:.3f} | {b / a:.2f} |")
    return "\n".join(lines)
