"""Issue 28 item 9: a study's tables as pandas DataFrames (Study.to_dataframe, records_frame).
The oracle is study.json itself (Study.to_json through json): every frame row holds the
JSON row's values under the JSON keys, JSON null and a missing key read as NA."""

from __future__ import annotations

import json
import sys

import pandas as pd  # the "frames" extra, in the test extra too
import pytest
from weldcpp.study import run_study


@pytest.fixture(scope="module")
def study():
    # Case 1 (a height, a single seam) and case 5 (counts per seam: lists and dicts in its
    # rows), both robots so that the comparison has a ranking.
    return run_study(["case1", "case5"], robots=["ur_like", "puma_like"], relaxed=False)


def _same(frame_value, json_value) -> bool:
    if json_value is None:
        return frame_value is None or (not isinstance(frame_value, (list, dict)) and bool(pd.isna(frame_value)))
    if isinstance(json_value, bool):
        return bool(frame_value) is json_value and not isinstance(frame_value, float)
    if isinstance(json_value, (int, float)):
        return float(frame_value) == float(json_value)
    return frame_value == json_value


@pytest.mark.parametrize("table", ["summary", "records"])
def test_frame_rows_are_the_json_rows(study, table):
    rows = json.loads(json.dumps(study.to_json()))[table]
    frame = study.to_dataframe() if table == "summary" else study.records_frame()
    assert len(frame) == len(rows) > 0
    keys = list(dict.fromkeys(k for r in rows for k in r))  # every key, in first-seen order
    assert list(frame.columns) == keys
    for i, row in enumerate(rows):
        for k in keys:
            assert _same(frame.iloc[i][k], row.get(k)), (table, i, k, frame.iloc[i][k], row.get(k))


def test_frame_dtypes_keep_numbers_numeric(study):
    records = study.records_frame()
    assert records["criterion_value"].dtype.kind == "f"
    assert records["feasible"].dtype.kind == "b"
    assert records["qd_max_joint"].dtype.kind in "iu" or str(records["qd_max_joint"].dtype) == "Int64"
    assert records["best"].sum() == sum(r["best"] for r in study.records)


def test_nulls_keep_integers_and_bools():
    from weldcpp.frames import frame

    # A joint number or a verdict with a null (a posture without IK) stays an integer / a
    # bool in pandas' nullable dtypes, where pandas alone makes 3.0 or an object column.
    f = frame([{"joint": 3, "ok": True, "pair": ["a", "b"]}, {"joint": None, "ok": None}])
    assert str(f["joint"].dtype) == "Int64" and f["joint"].iloc[0] == 3 and pd.isna(f["joint"].iloc[1])
    assert str(f["ok"].dtype) == "boolean" and f["ok"].iloc[0]
    assert f["pair"].iloc[0] == ["a", "b"] and pd.isna(f["pair"].iloc[1])


def test_other_sections(study):
    for table in ("runs", "bases", "comparison", "dynamics"):
        assert len(study.to_dataframe(table)) == len(study.to_json()[table])
    with pytest.raises(ValueError, match="table: expected one of"):
        study.to_dataframe("nope")


def test_without_pandas_the_error_names_the_extra(study, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas raises ImportError
    with pytest.raises(ImportError, match=r"pip install 'weldcpp\[frames\]'"):
        study.to_dataframe()
