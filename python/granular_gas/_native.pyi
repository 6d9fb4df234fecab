"""Type stubs of granular_gas._native (the compiled part of granular_gas).

Units: lengths m, times s, speeds m/s, masses kg, rates 1/s; temperatures in
the paper's units T = E / (N m v_r^2) (Cafiero, Luding and Herrmann, PRL 84,
6014 (2000)). Equation numbers are the paper's.
"""

from os import PathLike
from typing import Any, Literal, Optional, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike[str]]

class Box(TypedDict):
    """The periodic box as freud and HOOMD-blue take it (m)."""

    Lx: float
    Ly: float
    Lz: float
    xy: float
    xz: float
    yz: float
    dimensions: int

class SimulationError(RuntimeError):
    """The engine stopped: runaway heating, inelastic collapse, or driving
    with delta >= 3/2 (no steady state). The gas stays valid as it was at the
    last event."""

class Simulation:
    """A two-dimensional granular gas of inelastic hard disks (restitution r)
    in a periodic box, kicked every 1/f_dr by v' = v + xi |v|^delta
    v_r^(1-delta) (Eq. (1)), with the TC model against inelastic collapse,
    simulated event by event.

    Built as the command line's ``run`` builds it: a lattice (or Monte Carlo)
    start, elastic equilibration, then dissipation and driving switched on at
    time 0. Same preset, parameters and seed: the same gas, bit for bit.

    Keywords (checked as the command line checks them; ValueError names a
    bad value and its allowed range, TypeError a wrong type or keyword):
    n (disks), nu (area fraction), r (restitution), delta (driving
    exponent), h_dr (driving rate H_dr of Eq. (2), 1/s), f_dr (kicks per
    second, 1/s), a (radius, m), m (mass, kg), v_r (reference speed, m/s),
    v_floor (speed floor of singular driving, m/s), t_c (TC-model duration,
    s), seed, t0 (starting temperature), equilibration ("events" or
    "monte-carlo"), t_equil (s).
    """

    def __init__(
        self,
        preset: Optional[str] = None,
        seed: Optional[int] = None,
        *,
        n: int = ...,
        nu: float = ...,
        r: float = ...,
        delta: float = ...,
        h_dr: float = ...,
        f_dr: float = ...,
        a: float = ...,
        m: float = ...,
        v_r: float = ...,
        v_floor: float = ...,
        t_c: float = ...,
        t0: Optional[float] = ...,
        equilibration: Optional[Literal["events", "monte-carlo"]] = ...,
        t_equil: Optional[float] = ...,
    ) -> None: ...
    def advance(self, dt: float) -> None:
        """Advances the gas by dt >= 0 s. Releases the GIL; Ctrl-C stops it
        within about 50 ms and leaves a valid gas. SimulationError if the
        engine stops."""
    def run_until(self, t: float) -> None:
        """Advances the gas to time t (s after switch-on, not before now)."""
    def set(self, *, r: float = ..., delta: float = ..., h_dr: float = ...) -> None:
        """Changes live parameters as the window's sliders do, from the next
        collision or kick on. All are checked first: on a ValueError nothing
        changes."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """(N, 2) positions, m, in [0, L), disk-identity order (a copy)."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """(N, 2) velocities, m/s, disk-identity order (a copy)."""
    @property
    def time(self) -> float:
        """Simulated time since switch-on, s."""
    @property
    def temperature(self) -> float:
        """T = E / (N m v_r^2), paper's units."""
    @property
    def t_mf(self) -> Optional[float]:
        """Eq. (4)'s T_mf = (H_dr / (G_r A))^(2/(3 - 2 delta)) for the
        parameters in force; None without a steady state (no driving, or
        delta >= 3/2)."""
    @property
    def collisions(self) -> int:
        """Collisions since switch-on."""
    @property
    def n(self) -> int:
        """Number of disks N."""
    @property
    def diameter(self) -> float:
        """Disk diameter 2a, m."""
    @property
    def box(self) -> Box:
        """The periodic box, freud/HOOMD style (2D, L x L, m). freud centres
        boxes on the origin: freud.box.Box.from_box(sim.box).wrap(points)."""
    @property
    def params(self) -> dict[str, Any]:
        """The parameters in force (live changes included), as keywords."""
    def snapshot(
        self,
        color: Literal["uniform", "speed", "order"] = "uniform",
        size: int = 1024,
        palette: Literal["paper", "projector"] = "paper",
        path: Optional[_Path] = None,
    ) -> npt.NDArray[np.uint8]:
        """(size, size, 3) RGB picture from the headless renderer: the pixels
        ``granular-gas snapshot`` writes. "order" colours by the local
        hexatic order q6 (crystalline clusters). path: also write the PNG."""
    def save(self, path: _Path) -> None:
        """Writes the gas (checkpoint container: versioned, checksummed,
        atomic); Simulation.load continues it bit for bit."""
    @staticmethod
    def load(path: _Path) -> Simulation:
        """A gas saved by save(), or a ``granular-gas run --checkpoint`` file,
        checked first (ValueError names the rule a damaged file breaks;
        FileNotFoundError if missing)."""
    def write_dump(self, path: _Path) -> None:
        """The present state as the CSV of ``granular-gas run --dump``."""
    def write_gsd(self, path: _Path, every: float, t_end: float) -> int:
        """Advances to t_end (s), writing a GSD frame (HOOMD-blue's schema:
        box, dimensions 2, N, position (centred, z = 0), velocity, diameter,
        typeid; log/time, log/temperature, log/collisions) now and every
        ``every`` s up to t_end. The file appears only when complete.
        Returns the number of frames."""

def run(
    preset: Optional[str] = None,
    seed: Optional[int] = None,
    **params: Any,
) -> dict[str, Any]:
    """One run under the paper's protocol, as ``granular-gas run --json``:
    the report (window averages, T/T_mf, the declared fit of alpha, and the
    steady-state evidence: transient, drift test, stationary). Keywords: those
    of Simulation and t_end, sample, transient, t_max (s)."""

def presets() -> list[str]:
    """The names of the presets."""
