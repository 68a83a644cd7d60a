"""The study: every (case, robot, base, seam, camera) evaluated, then aggregated into the
case criteria, the best base and posture per (case, robot), and the morphology comparison
(spec/welding.md "Criteria of the application cases").

>>> study = weldcpp.study.run_study(["case1"], jobs=1)
>>> study.summary[0]["best_base"], study.summary[0]["relative_pct"]

One module per stage, in the order the pipeline (pipeline.run_study) runs them:
plan (the runs, the criterion seams), run (each run evaluated), records (what study.json
keeps of a run), aggregate (per base and per (case, robot)), dynamics (the torques the
paper neglects), relaxed (the closest feasible parameters and relaxed counts), compare
(the morphology comparison). The conventions are in plan's docstring and the README.

``plan``, ``aggregate`` and ``compare`` name both a stage module and its function: as
attributes of this package they are the functions (as before the package); a stage's
other names are imported from the module, e.g. ``from weldcpp.study.plan import
load_case_cached``.
"""

from __future__ import annotations

from .aggregate import aggregate, fewest_bases
from .compare import REFERENCE, choose_reference, compare, compared_value, rank, ranking_text, relative_pct
from .pipeline import Study, run_study
from .plan import (
    CAMERAS,
    KEPT,
    SINGLE_SEAM,
    RunSpec,
    StudyError,
    case_ids,
    case_ref,
    chains,
    criterion_seams,
    load_case_cached,
    plan,
    resolve_case,
)
from .records import posture_record, profile_of, run_record
from .run import execute, pool_map, run_one

__all__ = ["CAMERAS", "KEPT", "REFERENCE", "SINGLE_SEAM", "RunSpec", "Study", "StudyError", "aggregate",
           "case_ids", "case_ref", "chains", "choose_reference", "compare", "compared_value", "criterion_seams", "execute", "fewest_bases",
           "load_case_cached", "plan", "pool_map", "posture_record", "profile_of", "rank", "ranking_text", "relative_pct", "resolve_case",
           "run_one", "run_record", "run_study"]
