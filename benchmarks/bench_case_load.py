"""Reading a bundled case file: weldcpp.load_case (issue 16's defensive reader: regular-file
and size checks, UTF-8, libyaml with a nesting check on the parser's events and unique
keys, then the schema and the seams) next to the plain reading it replaced (PyYAML's
yaml.safe_load, pure Python, then the same schema and seams), in the same run.

    .venv/bin/python benchmarks/bench_case_load.py [--calls 20]

The load average (uptime) is printed beside the figures: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import weldcpp
import yaml
from common import per_call_us, table
from weldcpp.case_schema import CaseSpec
from weldcpp.cases import Case


def plain_load(path: Path) -> Case:
    """The reading before issue 16: no file checks, PyYAML's pure-Python safe loader."""
    return Case(CaseSpec.model_validate(yaml.safe_load(path.read_text())), path.resolve())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=20)
    args = ap.parse_args()
    rows = []
    for path in weldcpp.cases.bundled():
        assert plain_load(path).spec == weldcpp.load_case(path).spec  # the same case either way
        ours = per_call_us(lambda p=path: weldcpp.load_case(p), args.calls)
        peer = per_call_us(lambda p=path: plain_load(p), args.calls)
        rows.append((path.name, ours, peer))
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} "
          f"(1, 5, 15 min)")
    print(table(rows, "load_case", "safe_load + schema"))


if __name__ == "__main__":
    main()
