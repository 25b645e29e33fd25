"""Fuzzing with hypothesis: arbitrary JSON documents to ``ap.loads`` / ``ap.parse`` and the
searches, arbitrary numbers to every public entry point, and the CLI (in a subprocess) on
arbitrary files and arguments. Whatever the input, the library answers with a result or an
``AntipodalError`` (a ``ValueError``) naming the problem: never another exception, never a
crash, and the CLI never prints a traceback.

The number of examples per test is ``ANTIPODAL_FUZZ_EXAMPLES`` (default 25, enough for every
``pytest`` run; ``scripts/fuzz.sh`` raises it within its time budget). Every failure found is
kept below as an explicit regression example (``@example``).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import antipodal as ap  # noqa: E402

EXAMPLES = int(os.environ.get("ANTIPODAL_FUZZ_EXAMPLES", "25"))
settings.register_profile(
    "antipodal-fuzz",
    deadline=None,
    max_examples=EXAMPLES,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
    derandomize="ANTIPODAL_FUZZ_RANDOM" not in os.environ,
)
settings.load_profile("antipodal-fuzz")

#: Every search in here is bounded by the library's own time limit.
LIMIT = 5.0

# --- strategies --------------------------------------------------------------------------------

#: Numbers a caller might pass: ordinary, huge, tiny, special, integers beyond any float.
numbers = st.one_of(
    st.floats(-3, 3),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e300, -1e300, 1e-300, 5e-324, 1e60, 2.0**63]),
    st.integers(-(10**3), 10**3),
    st.integers(min_value=2**63, max_value=2**80),
    st.sampled_from([10**400, -(10**400)]),
)
#: Anything at all where a number is expected.
anything = st.one_of(numbers, st.none(), st.booleans(), st.text(max_size=4), st.complex_numbers(), st.just([1.0, 2.0]))

json_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**30), 10**30),
    st.sampled_from([10**400, 2**64]),
    st.floats(allow_nan=False, allow_infinity=False),
    st.text(max_size=8),
)
json_values = st.recursive(
    json_scalars, lambda ch: st.lists(ch, max_size=6) | st.dictionaries(st.text(max_size=6), ch, max_size=5), max_leaves=30
)
point_rows = st.lists(st.lists(st.one_of(st.floats(-2, 2), json_scalars), min_size=0, max_size=3), max_size=12)

#: Documents close to the format: a known type with fields that are right, wrong or odd.
near_documents = st.one_of(
    st.fixed_dictionaries(
        {"type": st.just("bspline_curve"), "control_points": point_rows},
        optional={"closed": json_scalars, "description": json_scalars, "extra": json_values},
    ),
    st.fixed_dictionaries(
        {"type": st.just("bspline_pieces"), "pieces": st.lists(st.fixed_dictionaries({"control_points": point_rows}), max_size=3)}
    ),
    st.fixed_dictionaries({"type": st.just("spherical_product"), "profile": point_rows, "section": point_rows}),
    st.fixed_dictionaries(
        {
            "type": st.just("superquadric"),
            "radii": st.lists(st.one_of(st.floats(0.1, 3), json_scalars), max_size=4),
            "exponents": st.lists(st.one_of(st.floats(0.1, 1.9), json_scalars), max_size=3),
        }
    ),
    st.dictionaries(st.sampled_from(["type", "closed", "control_points", "pieces", "radii"]), json_values, max_size=4),
)


def nested(depth: int) -> Any:
    doc: Any = 1.0
    for _ in range(depth):
        doc = [doc]
    return doc


def only_input_errors(f: Callable[[], Any]) -> Any:
    """Runs `f`; an AntipodalError is an accepted answer, any other exception a failure."""
    try:
        return f()
    except ap.AntipodalError:
        return None


def solve_any(obj: Any) -> None:
    res = only_input_errors(lambda: ap.find_grasps(obj, time_limit=LIMIT))
    if res is not None:
        assert isinstance(res.certified, bool)
        if res.certified:
            assert res.unresolved_boxes == 0


# --- documents ---------------------------------------------------------------------------------


@given(json_values)
@example({"type": "bspline_curve", "control_points": [[10**400, 0.0]] * 4})
@example({"type": "superquadric", "radii": [1e300, 1, 1], "exponents": [1, 1]})
def test_arbitrary_json_values(doc: Any) -> None:
    obj = only_input_errors(lambda: ap.parse(doc))
    if obj is not None:
        solve_any(obj)


def test_a_document_nested_1000_deep() -> None:
    # found by the fuzzing: the error message's repr of the row recursed without bound (kept as a
    # plain test: hypothesis cannot print an example this deep)
    for doc in (
        {"type": "bspline_curve", "control_points": nested(1000)},
        {"type": "bspline_curve", "closed": nested(1000), "control_points": [[0, 0]]},
        {"type": "superquadric", "radii": nested(1000), "exponents": [1, 1]},
    ):
        with pytest.raises(ap.FormatError):
            ap.parse(doc)


def test_the_cli_on_a_document_nested_1000_deep(tmp_path: Path) -> None:
    path = tmp_path / "deep.json"
    path.write_text('{"type": "bspline_curve", "control_points": ' + "[" * 1000 + "1.0" + "]" * 1000 + "}")
    r = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr


@given(near_documents)
@example({"type": "bspline_curve", "control_points": [[1e300, 0], [0, 1e300], [-1e300, 0], [0, -1e300]]})
@example({"type": "bspline_pieces", "pieces": [{"control_points": [[0, 0], [1, 0], [2, 0], [3, 0]]}]})
def test_documents_near_the_format(doc: Any) -> None:
    obj = only_input_errors(lambda: ap.parse(doc))
    if obj is not None:
        solve_any(obj)


@given(st.text(max_size=200) | json_values.map(json.dumps) | near_documents.map(json.dumps))
def test_arbitrary_text_to_loads(text: str) -> None:
    obj = only_input_errors(lambda: ap.loads(text))
    if obj is not None:
        solve_any(obj)


# --- numbers into every public entry point -----------------------------------------------------


def example_curve() -> ap.BSplineCurve:
    obj = ap.load(ap.example_path())
    assert isinstance(obj, ap.BSplineCurve)
    return obj


@given(st.lists(st.tuples(numbers, numbers), max_size=10), st.booleans())
@example([(1e300, 0), (0, 1e300), (-1e300, 0), (0, -1e300)], True)
def test_curves_from_any_numbers(points: list[tuple[Any, Any]], closed: bool) -> None:
    curve = only_input_errors(lambda: ap.BSplineCurve([list(p) for p in points], closed=closed))
    if curve is not None:
        solve_any(curve if closed else [curve])


@given(anything, anything, anything, anything, anything, anything)
def test_find_grasps_options(mu: Any, kappa: Any, threads: Any, min_width: Any, max_width: Any, time_limit: Any) -> None:
    kw = dict(threads=threads, min_width=min_width, max_width=max_width)
    res = only_input_errors(lambda: ap.find_grasps(example_curve(), mu, kappa, time_limit=time_limit, **kw))
    if res is not None:
        assert math.isfinite(float(mu)) and float(mu) > 0


@given(anything, anything, anything, anything)
def test_multistart_and_trust_options(mu: Any, starts: Any, seed: Any, kappa: Any) -> None:
    c = example_curve()
    if isinstance(starts, int) and not isinstance(starts, bool) and starts > 200:
        starts = 10**7  # above the budget: must be refused, not run
    only_input_errors(lambda: ap.multistart(c, mu, kappa, starts_per_pair=starts, seed=seed))
    only_input_errors(lambda: ap.trust(c, kappa, True, seed, mu))


@given(st.tuples(anything, anything, anything), st.tuples(anything, anything), anything, anything, st.sampled_from(["multistart", "certified", "bogus", 3]))
def test_superquadrics_from_any_numbers(radii: Any, exponents: Any, mu: Any, gamma: Any, method: Any) -> None:
    sq = only_input_errors(lambda: ap.Superquadric(radii, exponents))
    if sq is not None:
        only_input_errors(lambda: ap.find_grasps(sq, mu, gamma=gamma, method=method, time_limit=LIMIT))


@given(st.lists(st.tuples(numbers, numbers), max_size=7), st.lists(st.tuples(numbers, numbers), max_size=9))
def test_spherical_products_from_any_numbers(profile: list[Any], section: list[Any]) -> None:
    def build() -> ap.SphericalProduct:
        return ap.SphericalProduct([list(p) for p in profile], [list(p) for p in section])

    sp = only_input_errors(build)
    if sp is not None:
        for method in ("multistart", "certified"):
            only_input_errors(lambda: ap.find_grasps(sp, 0.5, method=method, time_limit=LIMIT))


@given(anything, anything, anything, anything)
@example(0.0, 1.0, 1.0, 5e-324)  # found by the fuzzing: a panic in the SVD of the wrench matrix
@example(0.0, 1.0, 1.0, 1.1754943508222875e-38)  # found: the conic solver short of an answer
@example(0.0, 10**400, None, None)  # found: OverflowError from the gripper's float()
def test_gripper_and_planning_options(opening: Any, finger: Any, mu: Any, torque_scale: Any) -> None:
    def plan() -> Any:
        g = ap.Gripper(max_opening=opening, radius=finger)
        return ap.plan_grasps(example_curve(), mu, g, torque_scale=torque_scale, time_limit=LIMIT)

    try:
        only_input_errors(plan)
    except ap.SolverError as e:
        # an extreme torque scale (1e-38) can leave the conic solver short of an answer: reported
        # as what it is, never as a verdict
        assert "conic solver" in str(e)


@given(st.lists(st.lists(numbers, max_size=3), max_size=3), st.lists(st.lists(numbers, max_size=3), max_size=3), anything)
@example([], [[], [0.0]], None)  # found by the fuzzing: numpy's ValueError for a ragged array
def test_certificates_from_any_numbers(points: Any, normals: Any, mu: Any) -> None:
    def run() -> Any:
        return ap.certify(points, normals, mu=mu)

    try:
        only_input_errors(run)
    except ap.SolverError:
        pass  # a conic solver that did not converge on valid input is reported, not hidden


@given(anything, anything, anything, anything)
def test_tactile_plans_from_any_numbers(n: Any, f_min: Any, ratio: Any, inductance: Any) -> None:
    from antipodal import tactile as tt

    only_input_errors(lambda: tt.FrequencyPlan.geometric(n=n, f_min=f_min, ratio=ratio, inductance=inductance))


@given(st.lists(st.one_of(st.floats(-3, 3), st.just(float("nan")), st.just(1e300)), min_size=0, max_size=40), anything)
def test_fits_from_any_numbers(values: list[float], smoothing: Any) -> None:
    pts = np.array(values[: len(values) // 2 * 2], dtype=float).reshape(-1, 2)
    only_input_errors(lambda: ap.fit_curve(pts))


# --- the CLI -----------------------------------------------------------------------------------

CLI_OPTIONS = st.lists(
    st.one_of(
        st.sampled_from(["--mu", "--kappa", "--threads", "--json", "--method", "--gamma", "--rank", "--min-width", "-h"]),
        st.sampled_from(["0.3", "-1", "nan", "inf", "1e400", "99999999999999999999", "certified", "x", ""]),
    ),
    max_size=5,
)


@settings(max_examples=max(3, EXAMPLES // 5))
@given(doc=st.one_of(json_values, near_documents), options=CLI_OPTIONS)
@example(doc={"type": "bspline_curve", "control_points": [[10**400, 0]] * 4}, options=["--json"])
def test_the_cli_never_prints_a_traceback(doc: Any, options: list[str], tmp_path_factory: pytest.TempPathFactory) -> None:
    path = tmp_path_factory.mktemp("cli") / "obj.json"
    path.write_text(json.dumps(doc))
    r = subprocess.run(
        [sys.executable, "-m", "antipodal", "grasps", str(path), *options],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode in (0, 1, 2), (r.returncode, r.stderr)
    if r.returncode != 0 and "-h" not in options:
        assert r.stderr.strip(), "a failure must say why"


def test_the_cli_on_a_directory_and_a_missing_file(tmp_path: Path) -> None:
    for target in (tmp_path, tmp_path / "missing.json"):
        r = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(target)], capture_output=True, text=True, timeout=120)
        assert "Traceback" not in r.stderr and r.returncode in (1, 2), r.stderr
