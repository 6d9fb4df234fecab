"""A two-dimensional granular gas of inelastic hard disks with multiplicative
driving (Cafiero, Luding and Herrmann, PRL 84, 6014 (2000)), simulated event
by event: the engine, the paper's run protocol, the headless renderer and the
file formats of the ``granular-gas`` program, from NumPy.

>>> import granular_gas as gg
>>> sim = gg.Simulation(preset="fig3", seed=1)
>>> sim.advance(1.0)                    # seconds of simulated time
>>> sim.positions.shape                 # (N, 2) float64, m
(1089, 2)
>>> sim.temperature / sim.t_mf          # T over Eq. (4)'s mean field

Units: lengths m, times s, speeds m/s, masses kg; temperatures in the paper's
units T = E / (N m v_r^2).
"""

from ._native import Simulation, SimulationError, __version__, presets, run

__all__ = ["Simulation", "SimulationError", "presets", "run", "freud_box", "freud_system",
           "__version__"]


def freud_box(sim):
    """The periodic box of ``sim`` as a ``freud.box.Box`` (2D, centred on the
    origin as freud's boxes are). Needs freud (``pip install freud-analysis``)."""
    try:
        import freud
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "freud_box needs freud: pip install freud-analysis "
            "(sim.box, a dict, is taken by freud's functions as it is)"
        ) from e
    return freud.box.Box.from_box(sim.box)


def freud_system(sim):
    """``(box, points)`` as freud's ``compute(system=...)`` takes it: the box
    of :func:`freud_box` and the positions as (N, 3) float64 points with z = 0,
    shifted by -L/2 into freud's box centred on the origin (m)."""
    import numpy as np

    box = freud_box(sim)
    half = 0.5 * sim.box["Lx"]
    pos = sim.positions - half
    return box, np.column_stack([pos, np.zeros(len(pos))])
