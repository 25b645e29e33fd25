# Type stubs of the tactile classes and functions of antipodal._native (merge into _native.pyi).
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

_ContactT = Tuple[int, float, Optional[float]]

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

class TactileCover:
    def __init__(
        self,
        shape: str = "cylinder",
        radius: float = 0.05,
        length: float = 0.08,
        rings: int = 1,
        sectors: int = 8,
        gap: float = 0.05,
        centre: Tuple[float, float, float] = (0.0, 0.0, 0.0),
        carrier: str = "distal",
    ) -> None: ...
    def __len__(self) -> int: ...
    def point(self, label: int, position: float, theta1: float = 0.0, theta2: float = 0.0) -> Tuple[float, float, float]: ...
    def locate(
        self, point: Tuple[float, float, float], theta1: float = 0.0, theta2: float = 0.0
    ) -> Optional[Tuple[int, float]]: ...
    def describe(self) -> Dict[str, Any]: ...

class TactileCalibration:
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

class TactileReading:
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

class TactileDecoder:
    def __init__(self, calibration: TactileCalibration) -> None: ...
    def decode(self, reading: TactileReading) -> List[TactileContact]: ...
    def decode_details(self, reading: TactileReading) -> Dict[str, Any]: ...

class TactileSensorArray:
    def __init__(
        self,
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
    ) -> None: ...
    def __len__(self) -> int: ...
    def calibrate(self) -> TactileCalibration: ...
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
        adc_bits: Optional[int] = 12,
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
    ) -> TactileReading: ...

def tactile_monte_carlo(
    array: TactileSensorArray,
    *,
    calibration: Optional[TactileCalibration] = None,
    scenarios: int = 1000,
    max_contacts: int = 4,
    min_contacts: int = 1,
    settle: float = 2e-3,
    window: float = 5e-3,
    adc_bits: Optional[int] = 12,
    seed: int = 0,
    steady_state: bool = False,
    shared_strips: bool = False,
    threads: Optional[int] = None,
    amp_noise: float = 3e-9,
) -> Dict[str, Any]: ...
