"""Issue 30: names are identifiers, not paths. A case file's base or seam named `../x` or
`a/b`, or a robot named so, must not make any command write outside --out; names that
become one file name are refused, naming both; --out and --controller-files may not
overlap. Oracles: the file names derived by hand from the rule (weldcpp.file_names), and
the tree beside --out listed before and after each command."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml
from cli_run import run_cli
from weldcpp import file_names
from weldcpp.atomic import OutsideRoot, atomic_path, write_text
from weldcpp.cases import CaseError, bundled, load_case

CASE1 = next(p for p in bundled() if p.name.startswith("case1_"))
FAST = ["--robots", "ur_like", "--cameras", "front", "--no-relaxed", "--quiet", "--spin-step-deg", "30",
        "--jobs", "1"]


def tree(root: Path, skip: Path | None = None) -> dict[str, tuple]:
    """Every path under ``root`` (but ``skip``) -> (size, mtime) of a file, None for a
    folder (whose mtime changes with --out's creation beside it): what a command changed."""
    out = {}
    for dirpath, dirs, files in os.walk(root):
        d = Path(dirpath)
        if skip is not None and (d == skip or skip in d.parents):
            dirs[:] = []
            continue
        for name in dirs + files:
            p = d / name
            if p == skip:
                continue
            st = p.lstat()
            out[str(p.relative_to(root))] = None if p.is_dir() and not p.is_symlink() else (st.st_size, st.st_mtime_ns)
    return out


def case_file(folder: Path, bases: dict[str, str] | None = None, seams: dict[str, str] | None = None,
              case_id: str | None = None) -> Path:
    """Case 1 with its base and seam renamed (old name -> new) and its id changed."""
    data = yaml.safe_load(CASE1.read_text())
    for key, renames in (("bases", bases), ("seams", seams)):
        for old, new in (renames or {}).items():
            data[key][new] = data[key].pop(old)
    if case_id:
        data["id"] = case_id
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{case_id or 'case'}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


# --- the rule ------------------------------------------------------------------------------

@pytest.mark.parametrize(("name", "safe"), [
    ("A", "A"), ("1.1", "1.1"), ("ur_like", "ur_like"), ("a-b+c", "a-b+c"),
    ("a/b", "a_b"), ("../evil", "_._evil"), ("..", "_."), (".hidden", "_hidden"), ("", "_"),
    ("a b\tc\nd", "a_b_c_d"), ("C:\\x", "C__x"), ("/../../x", "_.._.._x"), ("Naht \u00fc", "Naht_\u00fc"),
    ("\x1b[31mred", "__31mred"),
])
def test_safe_name_by_hand(name, safe):
    assert file_names.safe_name(name) == safe


def test_long_names_are_cut_and_stay_apart():
    a, b = "x" * 100 + "a", "x" * 100 + "b"
    sa, sb = file_names.safe_name(a), file_names.safe_name(b)
    assert len(sa) == len(sb) == file_names.MAX_NAME_CHARS and sa != sb
    assert sa.startswith("x" * (file_names.MAX_NAME_CHARS - 9) + "-")


def test_atomic_writer_refuses_a_file_outside_its_root(tmp_path):
    root = tmp_path / "out"
    root.mkdir()
    before = tree(tmp_path)
    for target in (root / ".." / "evil.txt", root / "a" / ".." / ".." / "evil.txt", tmp_path / "evil.txt", root):
        with pytest.raises(OutsideRoot, match="outside the output folder"):
            write_text(target, "x", root)
    (root / "link").symlink_to(tmp_path)  # a folder that leads out of --out
    with pytest.raises(OutsideRoot), atomic_path(root / "link" / "evil.txt", root):
        pass
    assert tree(tmp_path).keys() - before.keys() == {"out/link"}
    assert {k: v for k, v in tree(tmp_path).items() if k != "out/link"} == before
    assert write_text(root / "sub" / "ok.txt", "x", root).read_text() == "x"


# --- study ---------------------------------------------------------------------------------

def test_study_with_path_names_writes_only_under_out(tmp_path, capsys):
    """Before the fix: tables/case1_ur_like_/../../../evil.csv landed beside --out, the
    plot and the 3D page in nested folders."""
    work = tmp_path / "a" / "b" / "c"
    case = case_file(work, {"A": "/../../../evil"}, {"1": "a/b"})
    out = work / "out"
    before = tree(tmp_path)
    code, _, err = run_cli(["study", str(case), *FAST, "--out", str(out), "--export-3d"], capsys)
    assert code == 0, err
    assert tree(tmp_path, skip=out) == before  # nothing beside --out: no evil.csv, no folder
    stem = "case1_ur_like__.._.._.._evil"
    files = {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()}
    assert {f"tables/{stem}.csv", f"plots/{stem}_seama_b.png", f"3d/{stem}_seama_b_front.html",
            "plots/case1_ur_like_bases.png"} <= files
    assert all(p.parent in (out, out / "tables", out / "plots", out / "3d") for p in out.rglob("*") if p.is_file())
    html = (out / "study.html").read_text()
    assert f'href="3d/{stem}_seama_b_front.html"' in html  # the links follow the files' names


def test_two_bases_of_one_file_name_are_refused(tmp_path, capsys):
    data = yaml.safe_load(CASE1.read_text())
    data["bases"]["a/b"] = data["bases"]["A"]
    data["bases"]["a_b"] = data["bases"].pop("A")
    case = tmp_path / "c.yaml"
    case.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(CaseError) as e:
        load_case(case)
    assert str(e.value) == (f"{case}: bases 'a/b' and 'a_b' give the same file name 'a_b' (in file names, letters, "
                            "digits and . _ - + are kept and any other character becomes _); rename one")
    before = tree(tmp_path)
    code, _, err = run_cli(["study", str(case), *FAST, "--out", str(tmp_path / "out")], capsys)
    assert code == 2 and err.count("\n") == 1 and "'a/b' and 'a_b'" in err and "Traceback" not in err
    assert tree(tmp_path) == before  # no --out, no staging folder left


def test_runs_of_two_cases_sharing_a_file_name_are_refused(tmp_path, capsys):
    """Case p's base ur_like_A and case p_ur_like's base A: both tables would be
    p_ur_like_ur_like_A.csv."""
    one = case_file(tmp_path / "one", {"A": "ur_like_A"}, case_id="p")
    two = case_file(tmp_path / "two", case_id="p_ur_like")
    before = tree(tmp_path)
    code, _, err = run_cli(["study", str(one), str(two), *FAST, "--out", str(tmp_path / "out")], capsys)
    assert code == 2 and err.count("\n") == 1, err
    assert ("case 'p', robot 'ur_like', base 'ur_like_A' and case 'p_ur_like', robot 'ur_like', base 'A' give the "
            "same file name 'p_ur_like_ur_like_A'") in err
    assert tree(tmp_path) == before


def test_a_robot_name_is_not_a_path_in_the_cache(tmp_path, monkeypatch):
    """A URDF's <robot name> is anything: its cached copies are named by safe_name."""
    import xml.etree.ElementTree as ET

    from weldcpp import urdf_sources

    monkeypatch.setenv("WELDCPP_CACHE", str(tmp_path / "cache"))
    path = urdf_sources.write_copy(ET.fromstring('<robot name="x"/>'), "tools", "../../../evil", "k")
    assert path.parent.parent == tmp_path / "cache" / "tools" and path.name == "_._.._.._evil.urdf"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache"]


# --- export --------------------------------------------------------------------------------

@pytest.mark.parametrize("out", ["ctl/path.csv", "ctl", "ctl/sub/t.csv"])
def test_export_out_inside_controller_files_is_refused(tmp_path, capsys, out):
    """Before the fix: --out ctl/path.csv was overwritten by the controller's path.csv."""
    (tmp_path / "ctl").mkdir()
    before = tree(tmp_path)
    code, _, err = run_cli(["export", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1",
                        "--out", str(tmp_path / out) + ("" if out.endswith(".csv") else ".csv"),
                        "--controller-files", str(tmp_path / "ctl")], capsys)
    if not out.endswith(".csv"):  # ctl.csv: beside the folder, not in it: allowed
        assert code == 0, err
        return
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err, err
    assert f"--controller-files {tmp_path / 'ctl'}: " in err and "is inside the folder" in err
    assert tree(tmp_path) == before


def test_export_program_csv_beside_it_counts(tmp_path, capsys):
    """A program's trajectory .csv is written beside it: --out x.script with
    --controller-files x.csv would have the folder and the file share a name."""
    before = tree(tmp_path)
    code, _, err = run_cli(["export", "case1", "--robot", "ur_like", "--base", "A", "--seam", "1",
                        "--out", str(tmp_path / "x.script"), "--controller-files", str(tmp_path / "x.csv")], capsys)
    assert code == 2 and err.count("\n") == 1 and "is the folder itself" in err, err
    assert tree(tmp_path) == before
