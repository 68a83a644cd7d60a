"""A study's tables as pandas DataFrames (Study.to_dataframe, Study.records_frame): one row
per study.json row, the columns named as its keys. pandas is an optional extra
(``pip install 'weldcpp[frames]'``); nothing else in weldcpp imports it."""

from __future__ import annotations

EXTRA = "frames"


def pandas():
    """The pandas module, or an ImportError that says how to install it."""
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(f"weldcpp's DataFrames need pandas: pip install 'weldcpp[{EXTRA}]' "
                          "(or pip install pandas)") from None
    return pd


def _column_dtype(values: list) -> str | None:
    """The nullable dtype of a column with nulls whose other values are all ints or all bools:
    pandas would turn them into floats (a joint 3.0) or objects; None: pandas' own choice."""
    present = [v for v in values if v is not None]
    if not present or len(present) == len(values):
        return None
    if all(isinstance(v, bool) for v in present):
        return "boolean"
    if all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return "Int64"
    return None


def frame(rows: list[dict]):
    """A DataFrame of JSON-like rows: the union of their keys in first-seen order, a missing
    key or None as NA; nested values (a first failure, a list of bases) kept as they are."""
    pd = pandas()
    columns = list(dict.fromkeys(k for r in rows for k in r))
    data = {c: [r.get(c) for r in rows] for c in columns}
    out = pd.DataFrame({c: pd.Series(v, dtype=_column_dtype(v) or (object if _nested(v) else None))
                        for c, v in data.items()}, columns=columns)
    return out


def _nested(values: list) -> bool:
    # A column of dicts or lists stays object (pandas would try to expand a list of lists).
    return any(isinstance(v, (dict, list)) for v in values)


__all__ = ["EXTRA", "frame", "pandas"]
