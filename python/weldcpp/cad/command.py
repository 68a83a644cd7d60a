"""``weldcpp seams WORKPIECE.step``: the candidate fillet seams of a STEP assembly, one line
each (id, parts, length, kind, inside angle, accessible), and with ``--out`` a case file
of them (docs/cad.md). A bad file or option is one line on stderr and exit 2."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..messages import one_line, write_failure


def _picked(candidates, pick: str | None, accessible_only: bool):
    if pick is None:
        return [c for c in candidates if c.accessible or not accessible_only]
    wanted = [x.strip() for x in pick.split(",") if x.strip()]
    ids = {c.id: c for c in candidates}
    unknown = [w for w in wanted if w not in ids]
    if unknown:
        raise ValueError(f"--pick: no seam {', '.join(unknown)} (the seams found: {', '.join(ids) or 'none'})")
    return [ids[w] for w in dict.fromkeys(wanted)]


def table(candidates) -> list[str]:
    """The candidates as aligned lines, for the terminal."""
    rows = [("id", "parts (face / edge)", "length m", "kind", "angle deg", "accessible")]
    rows += [(c.id, f"{c.base_part} / {c.edge_part}", f"{c.length:.4f}", c.kind, c.angle_text,
              "yes" if c.accessible else "no") for c in candidates]
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return ["  ".join(v.ljust(w) for v, w in zip(r, widths)).rstrip() for r in rows]


def cmd_seams(args: argparse.Namespace) -> int:
    try:
        if not args.min_length >= 0:
            raise ValueError(f"--min-length: expected a length >= 0 m, got {args.min_length}")
        if not 0 < args.deflection_mm <= 10:
            raise ValueError(f"--deflection-mm: expected a chordal tolerance in (0, 10] mm, got {args.deflection_mm}")
        from . import find_seams, read_step, write_case

        t0 = time.perf_counter()
        parts = read_step(args.step)
        t1 = time.perf_counter()
        candidates = find_seams(parts, min_length_m=args.min_length)
        t2 = time.perf_counter()
        chosen = _picked(candidates, args.pick, not args.all)
    except ValueError as e:  # CadError, a bad option
        print(f"weldcpp seams: {one_line(e)}", file=sys.stderr)
        return 2
    print(f"{args.step}: {len(parts)} part(s) ({', '.join(p.name for p in parts)}), read in {t1 - t0:.2f} s; "
          f"{len(candidates)} seam(s) of at least {args.min_length:g} m found in {t2 - t1:.2f} s")
    for line in table(candidates):
        print(f"  {line}")
    if not candidates:
        print("no seam: no edge of one part lies on a face of another at an inside corner of 30-150 deg"
              + (" (a single part)" if len(parts) == 1 else ""))
    if args.out is None:
        return 0
    try:
        if not chosen:
            raise ValueError("--out: no seam to write (none found, or none accessible: --all writes those too)")
        out = write_case(Path(args.out), Path(args.step), parts, chosen, mount=args.mount,
                         deflection_m=args.deflection_mm * 1e-3)
    except ValueError as e:
        print(f"weldcpp seams: {one_line(e)}", file=sys.stderr)
        return 2
    except OSError as e:
        return write_failure("seams", "--out", args.out, e)
    print(f"wrote {out} with seams {', '.join(c.id for c in chosen)} and base A to start from "
          f"(weldcpp place {out} --robot ROBOT --base A --optimise)")
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("seams", help="the fillet seams of a STEP assembly, and a case file of them")
    p.add_argument("step", metavar="WORKPIECE.step", help="a STEP file (AP203/AP214/AP242), in any length unit")
    p.add_argument("--min-length", type=float, default=0.02, metavar="M",
                   help="leave out seams shorter than this (default 0.02 m)")
    p.add_argument("--out", metavar="CASE.yaml", help="write a case file of the seams (meshes in meshes/ beside it)")
    p.add_argument("--pick", metavar="S1,S3", help="the seams to write (default: every accessible one)")
    p.add_argument("--all", action="store_true", help="write the inaccessible seams too")
    p.add_argument("--mount", metavar="PART",
                   help="stand base A on this part (default: on a floor added under the workpiece)")
    p.add_argument("--deflection-mm", type=float, default=0.1, metavar="MM",
                   help="the meshes' chordal tolerance (default 0.1 mm)")
    p.set_defaults(func=cmd_seams)


__all__ = ["add_parser", "cmd_seams", "table"]
