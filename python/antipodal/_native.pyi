"""Type stubs of the native module ``antipodal._native`` (built from ``crates/antipodal-py``).

The Python package wraps these in friendlier objects; users normally import ``antipodal``.
Every error raised here about the input is an :class:`AntipodalError`, a subclass of
:class:`ValueError`; a solver failure or internal error is a :class:`SolverError` (a
:class:`RuntimeError`). Long calls take ``progress`` (a callable(done, total)) and stop on
Ctrl-C with ``KeyboardInterrupt``.
"""

from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "AntipodalError",
    "SolverError",
    "_panic_for_tests",
    "find_grasps_many",
    "plan_grasps_many",
    "BSplineCurve",
    "find_grasps_2d",
    "trust_2d",
    "multistart_2d",
    "TactileFrequencyPlan",
    "TactileCover",
    "TactileCalibration",
    "TactileReading",
    "TactileContact",
    "TactileDecoder",
    "TactileSensorArray",
    "TactileDriftTracker",
    "tactile_monte_carlo",
    "tactile_limits",
    "tactile_cramer_rao",
    "tactile_best_design",
    "tactile_stream",
    "tactile_decode_stream",
    "SphericalProduct",
    "Superquadric",
    "find_grasps_3d",
    "poles",
    "trust_3d",
    "plan_grasps_2d",
    "plan_grasps_3d",
    "certify_2d",
    "certify_soft_3d",
    "margin_2d",
    "margin_soft_3d",
    "fit_curve_2d",
    "fit_open_curves_2d",
    "contour_from_mask",
    "fit_superquadric_3d",
    "fit_spherical_product_3d",
    "tessellate",
]

__version__: str

class AntipodalError(ValueError): ...
class SolverError(RuntimeError):
    """A solver that failed on valid input, or an internal error (a Rust panic caught at the
    boundary). Not an AntipodalError."""

def _panic_for_tests(message: str, controlled_call: bool) -> None:
    """A testing hook: panics inside native work, to show that it becomes a SolverError."""
    ...

@final
class BSplineCurve:
    """A uniform cubic B-spline curve in the plane (docs/conventions.md §1–§4).

    closed=True: n >= 4 control points, parameter u in [0, n); closed=False: m + 3 control
    points, m >= 1 segments, u in [0, m]. Construction validates the curve: finite coordinates,
    enough points, regularity (p' != 0, proved from the hodograph's Bernstein bounds), and for a
    closed curve no self-intersection and a non-zero enclosed area.
    """

    def __new__(cls, control_points: npt.ArrayLike, closed: bool = True) -> BSplineCurve: ...
    @property
    def control_points(self) -> npt.NDArray[np.float64]: ...  # (n, 2)
    @property
    def closed(self) -> bool: ...
    @property
    def n_segments(self) -> int: ...
    @property
    def domain(self) -> tuple[float, float]: ...  # (0, n) closed, (0, m) open
    @property
    def signed_area(self) -> float: ...  # closed curves; 0.0 for open ones
    @property
    def orientation(self) -> int: ...  # +1 counter-clockwise, -1 clockwise, 0 open
    def evaluate(self, u: npt.ArrayLike) -> npt.NDArray[np.float64]: ...  # (k,) -> (k, 2)
    def derivative(self, u: npt.ArrayLike, order: int = 1) -> npt.NDArray[np.float64]: ...  # order 1..3
    def normal(self, u: npt.ArrayLike) -> npt.NDArray[np.float64]: ...  # outward unit normals (k, 2)
    def energy(self, u1: npt.ArrayLike, u2: npt.ArrayLike, kappa: float = 1.0) -> npt.NDArray[np.float64]: ...
    def gradient(self, u1: float, u2: float, kappa: float = 1.0) -> npt.NDArray[np.float64]: ...  # (2,)
    def hessian(self, u1: float, u2: float, kappa: float = 1.0) -> npt.NDArray[np.float64]: ...  # (2, 2)
    def force_closure(self, u1: float, u2: float, mu: float) -> Optional[str]: ...  # 'squeezing' | 'expanding' | None
    def min_friction(self, u1: float, u2: float) -> tuple[float, Optional[str]]: ...
    def region_boxes(self, mu: float, depth: int = 7) -> npt.NDArray[np.float64]:
        """Exact classification of the contact space [0,n)^2 into boxes.

        Returns (k, 6) rows (u1_lo, u1_hi, u2_lo, u2_hi, squeezing, expanding) where each state
        is 1.0 (the whole box is inside the region), 0.0 (wholly outside) or 0.5 (straddling:
        the box was subdivided down to ``depth`` and still contains the region's boundary).
        """
        ...

def find_grasps_2d(
    pieces: Sequence[BSplineCurve],
    mu: float,
    kappa: float = 1.0,
    threads: Optional[int] = None,
    min_width: Optional[float] = None,
    max_width: Optional[float] = None,
    excluded: Optional[Sequence[tuple[int, float, float]]] = None,
    time_limit: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> dict[str, Any]:
    """Every critical point of E on a closed curve (one piece) or on several open pieces.

    ``excluded``: (piece, u_lo, u_hi) parameter intervals where no finger may touch.
    The returned dict has the keys
      certified: bool, morse_consistent: bool, proof: {method: 'subdivision'|'multistart',
      boxes_examined, unresolved_boxes, singular_boxes, pairs_pruned}, morse_sum: int, unresolved_boxes: int, boxes_examined: int,
      critical_points: list of dicts with keys
        params [u1, u2] (u1 > u2 on one closed piece), pieces [i, j], points [[x,y],[x,y]],
        normals [[x,y],[x,y]], energy, width, index (0, 1, 2), kind ('min'|'saddle'|'max'|'degenerate'),
        grasp ('squeezing'|'expanding'|None), min_friction, force_closure (bool at mu),
        certified (bool: proved unique in its box), excluded (bool: filtered by width/interval)
      families: list of dicts with keys kind ('arc'), pieces, start {params, points}, end {params, points},
        length (in contact space), width_min, width_max, grasp, force_closure, samples: [u1, u2] params along it,
        morse_term (int: its term in the Morse identity when proved, else None), proof (str: how, or why not)
      morse_sum_families: int, the sum of the families' proved terms (the identity is
        morse_sum + morse_sum_families == morse_expected)
      global_max, global_min: index into critical_points of the force-closure point of largest /
        smallest energy among those not excluded, or None
      elapsed_s: float, threads: int
    """
    ...

def multistart_2d(
    pieces: Sequence[BSplineCurve],
    mu: float,
    kappa: float = 1.0,
    starts_per_pair: int = 36,
    seed: int = 0,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> list[dict[str, Any]]:
    """Critical points found by multistart Newton from seeded, stratified starts in every segment
    pair (uncertified: each dict as in find_grasps_2d's critical_points, with certified False).
    Deterministic for a seed whatever the number of threads."""
    ...

def trust_2d(
    curve: BSplineCurve,
    kappa: float = 1.0,
    maximize: bool = True,
    seed: int = 0,
    max_tunnels: int = 200,
    mu: float = 0.3,
    time_limit: Optional[float] = None,
) -> dict[str, Any]:
    """The paper's TRUST global optimiser (subenergy tunnelling, terminal repeller).

    The minimal grasp (maximize=False) is searched inside the force-closure region at ``mu``.
    Returns {params, points, energy, visited: list of {params, energy} local extrema met on the
    way, evaluations: int, critical: bool (a critical point of E), stopped: None or
    "time_limit" | "cancelled" | "budget" (the sweep ended early), elapsed_s: float}.
    """
    ...

# --- the tactile skin (crate `tactile`, wrapped by `antipodal.tactile`) ---
_ContactT = Tuple[int, float, Optional[float]]

@final
class TactileFrequencyPlan:
    @staticmethod
    def geometric(n: int, f_min: float, ratio: float, inductance: float) -> TactileFrequencyPlan: ...
    @staticmethod
    def from_frequencies(frequencies: Sequence[float], inductance: float) -> TactileFrequencyPlan: ...
    @staticmethod
    def from_components(inductances: Sequence[float], capacitances: Sequence[float]) -> TactileFrequencyPlan: ...
    @staticmethod
    def design(
        *,
        f_min: float,
        f_max: float,
        n: Optional[int] = None,
        inductance: Optional[float] = None,
        quality: Optional[float] = None,
        r0: float = 5.0,
        rho: float = 50.0,
        series_resistance: float = 20.0,
        contact_max: float = 0.0,
        tolerance: float = 0.02,
        calibrated: bool = True,
        settle: float = 2e-3,
        window: float = 5e-3,
        position_budget: float = 0.01,
        selectivity: float = 3.0,
    ) -> Tuple[TactileFrequencyPlan, Dict[str, Any]]: ...
    @property
    def frequencies(self) -> npt.NDArray[np.float64]: ...
    @property
    def inductances(self) -> npt.NDArray[np.float64]: ...
    @property
    def capacitances(self) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

@final
class TactileCover:
    def __new__(
        cls,
        shape: str = "cylinder",
        radius: float = 0.05,
        length: float = 0.08,
        rings: int = 1,
        sectors: int = 8,
        gap: float = 0.05,
        centre: Tuple[float, float, float] = ...,
        carrier: str = "distal",
    ) -> TactileCover: ...
    def __len__(self) -> int: ...
    def point(self, label: int, position: float, theta1: float = 0.0, theta2: float = 0.0) -> Tuple[float, float, float]: ...
    def locate(
        self, point: Tuple[float, float, float], theta1: float = 0.0, theta2: float = 0.0
    ) -> Optional[Tuple[int, float]]: ...
    def describe(self) -> Dict[str, Any]: ...

@final
class TactileCalibration:
    def __new__(
        cls,
        *,
        inductances: Sequence[float],
        capacitances: Sequence[float],
        r0: Sequence[float],
        rho: Sequence[float],
        series_resistance: float,
        transimpedance: float,
        open_conductance: float,
        open_capacitance: float,
        contact_excess: float,
        cover: TactileCover,
        topology: str = "A",
        stub: Optional[float] = None,
        coil_q: Optional[float] = None,
    ) -> TactileCalibration: ...
    @property
    def topology(self) -> str: ...
    @property
    def stub(self) -> Optional[float]: ...
    @property
    def coil_q(self) -> Optional[float]: ...
    @property
    def open_conductance(self) -> float: ...
    @property
    def contact_excess(self) -> float: ...
    @property
    def resonances(self) -> npt.NDArray[np.float64]: ...
    @property
    def inductances(self) -> npt.NDArray[np.float64]: ...
    @property
    def capacitances(self) -> npt.NDArray[np.float64]: ...
    @property
    def r0(self) -> npt.NDArray[np.float64]: ...
    @property
    def rho(self) -> npt.NDArray[np.float64]: ...
    @property
    def series_resistance(self) -> float: ...
    @property
    def transimpedance(self) -> float: ...
    @property
    def open_capacitance(self) -> float: ...
    @property
    def slowest_tau(self) -> float: ...
    @property
    def cover(self) -> TactileCover: ...
    def __len__(self) -> int: ...

@final
class TactileReading:
    @staticmethod
    def from_capture(
        samples: Union[Sequence[float], npt.NDArray[Any]],
        *,
        sample_rate: float,
        t0: float,
        tones: Sequence[float],
        drive: Sequence[Tuple[float, float]],
        theta1: float = 0.0,
        theta2: float = 0.0,
        adc_bits: Optional[int] = None,
        full_scale: Optional[float] = None,
    ) -> TactileReading: ...
    @property
    def adc_bits(self) -> Optional[int]: ...
    @property
    def full_scale(self) -> Optional[float]: ...
    @property
    def tones(self) -> npt.NDArray[np.float64]: ...
    @property
    def drive(self) -> npt.NDArray[np.complex128]: ...
    @property
    def samples(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def t0(self) -> Optional[float]: ...
    @property
    def sample_rate(self) -> Optional[float]: ...
    @property
    def clipped(self) -> int: ...
    @property
    def phasors(self) -> npt.NDArray[np.complex128]: ...
    @property
    def angles(self) -> Tuple[float, float]: ...

@final
class TactileContact:
    @property
    def label(self) -> int: ...
    @property
    def position(self) -> float: ...
    @property
    def raw_position(self) -> float: ...
    @property
    def point(self) -> Tuple[float, float, float]: ...
    @property
    def confidence(self) -> float: ...
    @property
    def conductance(self) -> float: ...
    @property
    def ambiguous(self) -> bool: ...
    @property
    def ambiguity(self) -> str: ...
    @property
    def hidden_from(self) -> float: ...

@final
class TactileDecoder:
    def __new__(cls, calibration: TactileCalibration, *, refine: bool = True, ring_up: bool = True) -> TactileDecoder: ...
    def decode(self, reading: TactileReading) -> List[TactileContact]: ...
    def decode_details(self, reading: TactileReading) -> Dict[str, Any]: ...
    def decode_strips(self, reading: TactileReading, strips: Sequence[Tuple[int, int]], margin: float = 0.02) -> List[Dict[str, Any]]: ...

@final
class TactileSensorArray:
    def __new__(
        cls,
        plan: TactileFrequencyPlan,
        *,
        r0: float = 5.0,
        rho: float = 50.0,
        source_resistance: float = 10.0,
        sense_resistance: float = 10.0,
        parasitic_capacitance: float = 100e-12,
        leakage_conductance: float = 0.0,
        coupling: float = 0.0,
        switch_capacitance: float = 0.0,
        tolerance: float = 0.0,
        seed: int = 0,
        contact_resistance: float = 0.0,
        contact_force_resistance: float = 0.0,
        contact_exponent: float = 1.0,
        contact_threshold: float = 0.1,
        cover: Optional[TactileCover] = None,
        inductance_tempco: float = 0.0,
        capacitance_tempco: float = 0.0,
        double_ended: Sequence[Tuple[int, int]] = ...,
        topology: str = "A",
        stub: Optional[float] = None,
        coil_q: Optional[float] = None,
    ) -> TactileSensorArray: ...
    @property
    def topology(self) -> str: ...
    def __len__(self) -> int: ...
    def calibrate(self) -> TactileCalibration: ...
    def calibrate_noisy(self, *, window: float = 5e-3, adc_bits: Optional[int] = ..., windows: int = 1, seed: int = 0) -> TactileCalibration: ...
    def nominal_calibration(self) -> TactileCalibration: ...
    @property
    def plan(self) -> TactileFrequencyPlan: ...
    @property
    def cover(self) -> TactileCover: ...
    def true_components(self) -> Dict[str, Any]: ...
    def spectrum(self, contacts: Sequence[_ContactT], frequencies: Sequence[float]) -> npt.NDArray[np.complex128]: ...
    def simulate(
        self,
        contacts: Sequence[_ContactT],
        *,
        settle: float = 2e-3,
        window: float = 5e-3,
        adc_bits: Optional[int] = ...,
        seed: int = 0,
        steady_state: bool = False,
        sample_rate: Optional[float] = None,
        drive: str = "schroeder",
        theta1: float = 0.0,
        theta2: float = 0.0,
        bounce_duration: Optional[float] = None,
        bounce_toggles: int = 4,
        before: Sequence[_ContactT] = ...,
        emi: Sequence[Tuple[float, float, float]] = ...,
        amp_noise: float = 3e-9,
        temperature: float = 300.0,
        full_scale: Optional[float] = None,
        min_settle_taus: float = 2.0,
        temperature_offset: float = 0.0,
    ) -> TactileReading: ...

@final
class TactileDriftTracker:
    def __new__(
        cls,
        calibration: TactileCalibration,
        *,
        inductance_tempco: float,
        capacitance_tempco: float,
        gain: float = 1.0,
        refine: bool = True,
    ) -> TactileDriftTracker: ...
    @property
    def estimate(self) -> float: ...
    def decode(self, reading: TactileReading) -> Tuple[List[TactileContact], Optional[float], float]: ...

def tactile_monte_carlo(
    array: TactileSensorArray,
    *,
    calibration: Optional[TactileCalibration] = None,
    scenarios: int = 1000,
    max_contacts: int = 4,
    min_contacts: int = 1,
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = ...,
    seed: int = 0,
    steady_state: bool = False,
    shared_strips: bool = False,
    threads: Optional[int] = None,
    amp_noise: float = 3e-9,
    bound: bool = False,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Dict[str, Any]: ...
def tactile_limits() -> Dict[str, Any]: ...
def tactile_stream(
    array: TactileSensorArray,
    timeline: Sequence[Tuple[float, Sequence[_ContactT]]],
    *,
    frames: int,
    window: float = 5e-3,
    adc_bits: Optional[int] = ...,
    seed: int = 0,
    sample_rate: Optional[float] = None,
    amp_noise: float = 3e-9,
    temperature: float = 300.0,
    full_scale: Optional[float] = None,
    before: Sequence[_ContactT] = ...,
) -> Dict[str, Any]: ...
def tactile_decode_stream(
    calibration: TactileCalibration,
    samples: Union[Sequence[float], npt.NDArray[Any]],
    *,
    sample_rate: float,
    t0: float,
    tones: Sequence[float],
    drive: Sequence[Tuple[float, float]],
    window: float,
    hop: float,
    refine: bool = True,
) -> List[Dict[str, Any]]: ...
def tactile_best_design(
    sampling_period: float,
    rmse: float,
    recall: float,
    *,
    adc_bits: int = 12,
    f_min: float = 10e3,
    f_max: float = 63e3,
    inductances: Sequence[float] = ...,
    settle_fractions: Sequence[float] = ...,
    phase_rules: Sequence[str] = ...,
    r0: float = 5.0,
    rho: float = 50.0,
    source_resistance: float = 10.0,
    sense_resistance: float = 10.0,
    tolerance: float = 0.02,
    array_seed: int = 1,
    max_contacts: int = 4,
    scenarios: int = 300,
    verify_scenarios: int = 2000,
    seed: int = 0,
) -> Tuple[TactileSensorArray, Dict[str, Any]]: ...
def tactile_cramer_rao(
    array: TactileSensorArray,
    contacts: Sequence[_ContactT],
    *,
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = ...,
    sample_rate: Optional[float] = None,
    drive: str = "schroeder",
    amp_noise: float = 3e-9,
    temperature: float = 300.0,
    full_scale: Optional[float] = None,
    min_settle_taus: float = 2.0,
) -> Dict[str, Any]: ...

# --- 3-D objects (crates/antipodal-py/src/surface.rs) ---

@final
class SphericalProduct:
    """s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u)); profile (m+3, 2) as (r, z), section (n, 2).

    Validated (R-1..R-3): regular curves, profile on the axis at both ends with horizontal
    tangents there and off the axis inside, section star-shaped about the axis.
    """

    def __new__(cls, profile: npt.ArrayLike, section: npt.ArrayLike) -> SphericalProduct: ...
    @staticmethod
    def capped(points: npt.ArrayLike, section: npt.ArrayLike) -> SphericalProduct: ...  # [top pole, interior..., bottom pole]
    @property
    def profile(self) -> npt.NDArray[np.float64]: ...  # (m + 3, 2)
    @property
    def section(self) -> npt.NDArray[np.float64]: ...  # (n, 2)
    @property
    def m(self) -> int: ...
    @property
    def n(self) -> int: ...
    def evaluate(self, u: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3)
    def normal(self, u: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3), outward

@final
class Superquadric:
    """Barr's superquadric: radii (a1, a2, a3) in (0, 1e60], exponents (e1, e2) in [0.05, 2)."""

    def __new__(cls, radii: tuple[float, float, float], exponents: tuple[float, float]) -> Superquadric: ...
    @property
    def radii(self) -> tuple[float, float, float]: ...
    @property
    def exponents(self) -> tuple[float, float]: ...
    def evaluate(self, eta: npt.ArrayLike, omega: npt.ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3)
    def normal(self, eta: npt.ArrayLike, omega: npt.ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3)

def find_grasps_many(
    objects: Sequence[Any],
    mu: float,
    kappa: float = 1.0,
    gamma: float = 0.1,
    method: str = "auto",
    seed: int = 0,
    starts_per_pair: int = 4,
    max_boxes: Optional[int] = None,
    min_width: Optional[float] = None,
    max_width: Optional[float] = None,
    time_limit: Optional[float] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> list[Any]:
    """find_grasps_2d / find_grasps_3d on every object (a BSplineCurve, a list of open pieces,
    a SphericalProduct or a Superquadric), in parallel across objects on one pool of
    ``threads`` workers (each object's search nested on it). In the order of ``objects``: each
    slot the result dict, or the exception (AntipodalError, SolverError) of that object.
    ``progress(done, total)`` counts objects."""
    ...

def plan_grasps_many(
    objects: Sequence[Any],
    mu: float,
    *,
    gripper: Mapping[str, Any],
    kappa: float = 1.0,
    gamma: float = 0.1,
    rank: str = "margin",
    torque_scale: Optional[float] = None,
    origin: Optional[Sequence[float]] = None,
    feasible_first: bool = True,
    time_limit: Optional[float] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> list[Any]:
    """plan_grasps_2d / plan_grasps_3d on every object (as for find_grasps_many), in parallel
    across objects on one pool of ``threads`` workers (each object's search and planning nested
    on it). The 3-D searches use plan_grasps_3d's defaults (method 'auto', seed 0, 4 starts per
    pair). ``origin``: a 2-D point (the planar objects' torque reference) or a 3-D one (the 3-D
    objects'); the objects of the other dimension take their centroid. In the order of
    ``objects``: each slot the dict of plan_grasps_2d / plan_grasps_3d (its elapsed_s that
    object's), or the exception (AntipodalError, SolverError) of that object.
    ``progress(done, total)`` counts objects."""
    ...

def find_grasps_3d(
    obj: Union[SphericalProduct, Superquadric],
    mu: float,
    kappa: float = 1.0,
    gamma: float = 0.1,
    threads: Optional[int] = None,
    seed: int = 0,
    starts_per_pair: int = 4,
    method: str = "auto",
    max_boxes: Optional[int] = None,
    time_limit: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> dict[str, Any]:
    """Every critical pair of E on a 3-D object: parallel multistart with the Morse check, or
    (method='certified', spherical products) Bernstein subdivision with Krawczyk, proved complete.

    Keys as find_grasps_2d, plus method ('multistart'|'certified'), starts, rounds, morse_expected (1),
    subsets (list of {subset, how, found}); each critical point has params [u1, v1, u2, v2],
    3-D points/normals, subset ('D21'..'D26'), index (0..4), index_method
    ('hessian'|'sign_pattern'|'flagged'), local_degree (the term in the Morse identity:
    (-1)**index, or at the pole pair the local degree of grad E; None if unknown), residual,
    certified (proved by the certified mode; False in the multistart one); families are
    {kind: 'degenerate_set', dimension, count, width_min, width_max, grasp, force_closure, samples}.
    """
    ...

def poles(obj: Union[SphericalProduct, Superquadric]) -> tuple[list[float], list[float]]: ...

def trust_3d(
    obj: Union[SphericalProduct, Superquadric],
    kappa: float = 1.0,
    maximize: bool = True,
    seed: int = 0,
    max_tunnels: int = 200,
    mu: float = 0.3,
    gamma: float = 0.1,
    time_limit: Optional[float] = None,
) -> dict[str, Any]:
    """TRUST on a 3-D object: the global max of E, or (maximize=False) its min inside the
    soft-finger force-closure region at ``mu`` (needs ``gamma > 0``).

    Keys as trust_2d, with params [p1, q1, p2, q2] (as find_grasps_3d's), 3-D points, and
    visited params of length 4. Reports one extremum, never a saddle.
    """
    ...

# --- feasibility: gripper, interference, certificates, ranking -------------------------

def plan_grasps_2d(
    pieces: Sequence[BSplineCurve],
    mu: float,
    *,
    gripper: Mapping[str, Any],
    kappa: float = 1.0,
    threads: Optional[int] = None,
    rank: str = "margin",
    torque_scale: Optional[float] = None,
    origin: Optional[Sequence[float]] = None,
    feasible_first: bool = True,
    time_limit: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> dict[str, Any]:
    """find_grasps_2d, then every critical point checked, certified and ranked.

    gripper: the dict of Gripper.native_kwargs() (min_opening, max_opening, tip "round" or
      "box", radius, width, thickness, finger_length, body_width, approach, cone_half_angle,
      tolerance; missing keys take Gripper's defaults).

    Returns {result: the dict of find_grasps_2d, planned: list (rank order) of dicts with keys
      index, feasible, opening_ok, collision_free, clearance, tip_clearance [2],
      body_clearance [2] (None without body), finger_gap, blocked_by [str], margin,
      certificate {force_closure, slack, rank_sigma, iterations, witness}, stability, stable,
      fingers [2] of {contact, normal, tip_center, axis, body_start, body_length, body_width};
      tolerance, error_bound, torque_scale, origin, elapsed_s}.
    """
    ...

def plan_grasps_3d(
    obj: Union[SphericalProduct, Superquadric],
    mu: float,
    *,
    gripper: Mapping[str, Any],
    gamma: float = 0.1,
    kappa: float = 1.0,
    threads: Optional[int] = None,
    seed: int = 0,
    starts_per_pair: int = 4,
    rank: str = "margin",
    torque_scale: Optional[float] = None,
    origin: Optional[Sequence[float]] = None,
    feasible_first: bool = True,
    time_limit: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> dict[str, Any]:
    """find_grasps_3d, then every critical pair tessellated-checked (proven mesh error bound),
    certified for soft fingers (mu, gamma) and ranked.

    Returns {result: the dict of find_grasps_3d, planned: list (rank order) of dicts with the
      keys of plan_grasps_2d (3-D points in fingers); tolerance, error_bound, triangles,
      torque_scale (default: the object's radius about origin), origin (default: the volume
      centroid), elapsed_s}.
    """
    ...

def certify_2d(
    points: Sequence[Sequence[float]], normals: Sequence[Sequence[float]], mu: float, torque_scale: float = 1.0
) -> dict[str, Any]:
    """Clarabel force-closure certificate of two planar point contacts with friction:
    {force_closure, slack, rank_sigma, iterations, witness}."""
    ...

def certify_soft_3d(
    points: Sequence[Sequence[float]],
    normals: Sequence[Sequence[float]],
    mu: float,
    gamma: float,
    torque_scale: float = 1.0,
) -> dict[str, Any]:
    """Clarabel force-closure certificate of two 3-D soft fingers (|tau_n| <= gamma f_n)."""
    ...

def margin_2d(
    points: Sequence[Sequence[float]],
    normals: Sequence[Sequence[float]],
    mu: float,
    torque_scale: float = 1.0,
    origin: Sequence[float] = ...,
) -> float:
    """Exact radius of the largest ball of scaled wrenches (f, tau/l) resisted with f_n <= 1."""
    ...

def margin_soft_3d(
    points: Sequence[Sequence[float]],
    normals: Sequence[Sequence[float]],
    mu: float,
    gamma: float,
    torque_scale: float = 1.0,
    origin: Sequence[float] = ...,
) -> float:
    """Cross-polytope margin of two soft fingers (the inscribed ball is between r/sqrt(6) and r)."""
    ...

def fit_curve_2d(
    points: npt.NDArray[np.float64],
    segments: Optional[int] = None,
    tol: Optional[float] = None,
    smooth: float = 0.0,
    ordered: Optional[bool] = None,
) -> dict[str, Any]:
    """A closed uniform cubic B-spline fitted to (n, 2) samples of a contour (ordered or not).

    Returns {curves: [BSplineCurve] (object frame), rotation (2x2), translation (2), hausdorff,
    rms, chamfer, diagonal, segments: [int], smooth: [float], reordered: bool}."""
    ...

def fit_open_curves_2d(
    arcs: Sequence[npt.NDArray[np.float64]],
    segments: Optional[int] = None,
    tol: Optional[float] = None,
    smooth: float = 0.0,
) -> dict[str, Any]:
    """One open uniform cubic B-spline per arc of an occluded contour (arcs in order); the
    dict of fit_curve_2d with one curve, segment count and bending weight per arc."""
    ...

def contour_from_mask(mask: npt.NDArray[np.float64], pixel_size: float = 1.0) -> tuple[npt.NDArray[np.float64], int]:
    """The outer contour (k, 2) of the largest region above 0.5 (marching squares), as
    (column, row) * pixel_size, and the number of closed loops the mask has."""
    ...

def fit_superquadric_3d(
    points: npt.NDArray[np.float64], outlier_ratio: float = 0.1, symmetry: str = "off"
) -> dict[str, Any]:
    """A superquadric with its pose fitted to (n, 3) points (EM with an outlier model and
    similarity switching; symmetry 'off', 'on' or 'auto': mirror a partial view about the plane
    through its rim before fitting, always or when the plain fit's coverage is low). Returns {object: Superquadric (own frame), rotation (3x3),
    translation (3), hausdorff, rms, chamfer, diagonal, coverage, inliers: [bool],
    warnings: [str]}."""
    ...

def fit_spherical_product_3d(
    points: npt.NDArray[np.float64],
    m: int = 6,
    n: int = 8,
    axis: Optional[Tuple[float, float, float]] = None,
) -> dict[str, Any]:
    """A spherical product with its pose fitted to (n, 3) points of a closed star-shaped surface
    (radii at fixed polar angles); the dict of fit_superquadric_3d with a SphericalProduct."""
    ...

def tessellate(obj: Union[BSplineCurve, SphericalProduct, Superquadric], tol: float) -> dict[str, Any]:
    """A polygon {vertices (k, 2), error_bound} of a closed curve, or a triangle mesh
    {vertices (k, 3), triangles [[i, j, k]], error_bound} of a surface, within tol (proved)."""
    ...
