"""The seams picked in ``weldcpp view --seams WORKPIECE.step`` (issue 29), with no viser in
it: which candidates are picked, and the case file written of them. The viewer's
checkboxes and its clicks in the 3D view both call this one state (weldcpp.viewer.
seam_picker), and the tests call it without a server."""

from __future__ import annotations

from pathlib import Path

from ..messages import one_line

CASE_SUFFIXES = (".yaml", ".yml")


def default_out(step_file: str | Path) -> Path:
    """The case file beside the STEP file, named after it: ``beam.step`` -> ``beam.yaml``."""
    step_file = Path(step_file)
    return step_file.with_name(step_file.stem + ".yaml")


class SeamPicks:
    """The candidates of one STEP assembly and which of them are picked (none at first).

    ``picked()`` and ``write()`` keep the candidates' order (S1, S2, ...), whatever the order
    of the clicks: the ids are weldcpp.cad.find_seams', and the case file lists the seams
    in the order ``weldcpp seams`` prints them."""

    def __init__(self, step_file: str | Path, parts: list, candidates: list, out: str | Path | None = None,
                 mount: str | None = None):
        self.step_file = Path(step_file)
        self.parts, self.candidates = list(parts), list(candidates)
        self.out = Path(out) if out is not None else default_out(self.step_file)
        self.mount = mount
        self._by_id = {c.id: c for c in self.candidates}
        self._picked: set[str] = set()

    def candidate(self, seam_id: str):
        if seam_id not in self._by_id:
            raise KeyError(f"no seam {seam_id!r} (the seams found: {', '.join(self._by_id) or 'none'})")
        return self._by_id[seam_id]

    def is_picked(self, seam_id: str) -> bool:
        self.candidate(seam_id)
        return seam_id in self._picked

    def set(self, seam_id: str, picked: bool) -> bool:
        """Pick (or drop) one seam; returns whether it changed."""
        before = self.is_picked(seam_id)
        (self._picked.add if picked else self._picked.discard)(seam_id)
        return before != bool(picked)

    def toggle(self, seam_id: str) -> bool:
        """Flip one seam; returns its new state (True: picked)."""
        self.set(seam_id, not self.is_picked(seam_id))
        return self.is_picked(seam_id)

    def picked(self) -> list:
        """The picked candidates, in the candidates' order."""
        return [c for c in self.candidates if c.id in self._picked]

    def write(self) -> Path:
        """Write the case file of the picked seams to ``out`` (weldcpp.cad.write_case: its
        meshes in meshes/ beside it); returns its path. ValueError (CadError) when nothing
        is picked or ``mount`` is no part; OSError when the file cannot be written."""
        from ..cad import CadError, write_case

        chosen = self.picked()
        if not chosen:
            raise CadError("no seam picked: tick a seam in the list, or click it in the view, first")
        if self.out.suffix.lower() not in CASE_SUFFIXES:
            raise CadError(f"--out {self.out}: expected a .yaml case file")
        return write_case(self.out, self.step_file, self.parts, chosen, mount=self.mount)

    def write_report(self) -> tuple[bool, str]:
        """``write()`` as the panel says it: (True, "wrote PATH: S1, S3") or (False, the
        error on one line). Never raises for a user's error or a disk's."""
        try:
            out = self.write()
        except ValueError as e:
            return False, one_line(e)
        except OSError as e:
            return False, f"{self.out}: cannot write ({e.strerror or e})"
        return True, f"wrote {out}: {', '.join(c.id for c in self.picked())}"


__all__ = ["CASE_SUFFIXES", "SeamPicks", "default_out"]
