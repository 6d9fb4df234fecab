"""Physics through the Python API, against independent numbers (theory and
exact results), as tests/physics.rs checks the engine itself."""

import math

import numpy as np
import pytest

import granular_gas as gg


def henderson(nu):
    """Henderson's contact value g(nu) = (1 - 7 nu/16) / (1 - nu)^2 of hard
    disks, written out here, not taken from the module."""
    return (1.0 - 7.0 * nu / 16.0) / (1.0 - nu) ** 2


def enskog_collision_frequency(p, temperature):
    """Enskog's collision frequency per disk, omega = G_r sqrt(T) / 2 with
    G_r = 8 a n sqrt(pi T_r / m) g(nu) of Eq. (3) (s^-1); T in the paper's
    units, T_r = m v_r^2."""
    side = math.sqrt(p["n"] * math.pi * p["a"] ** 2 / p["nu"])
    density = p["n"] / side**2
    g_r = 8.0 * p["a"] * density * math.sqrt(math.pi * p["v_r"] ** 2) * henderson(p["nu"])
    return g_r * math.sqrt(temperature) / 2.0


def test_the_elastic_gas_collides_at_enskogs_rate():
    # Elastic hard disks at nu = 0.34 keep T = 1 exactly (energy conserved)
    # and collide at Enskog's rate with Henderson's g(nu), good to a few
    # 0.1% at this density; ~4e5 collisions leave ~0.2% statistical error.
    # Tolerance 1%.
    sim = gg.Simulation(preset="elastic", seed=5)
    t0 = sim.temperature
    c0, time0 = sim.collisions, sim.time
    sim.advance(0.6)
    assert abs(sim.temperature / t0 - 1.0) < 1e-9, "an elastic gas keeps its energy"
    omega = 2.0 * (sim.collisions - c0) / (sim.n * (sim.time - time0))
    want = enskog_collision_frequency(sim.params, sim.temperature)
    assert sim.collisions > 300_000
    assert abs(omega / want - 1.0) < 0.01, (omega, want)


def test_the_elastic_gas_has_hendersons_pressure():
    # Z = P / (n k T) = 1 + 2 nu g(nu) (Henderson's equation of state for
    # hard disks). The run's report measures Z from the collision virial.
    report = gg.run(preset="elastic", seed=2, t_end=1.0)
    nu = report["params"]["nu"]
    want = 1.0 + 2.0 * nu * henderson(nu)
    assert abs(report["z"] / want - 1.0) < 0.01, (report["z"], want)


def test_the_elastic_gas_relaxes_to_a_maxwellian():
    # After many collisions the velocities of an elastic gas are Gaussian:
    # kurtosis of v_x 3 (error ~ sqrt(24 / samples)), and <v_x^2> = <v_y^2>.
    sim = gg.Simulation(preset="elastic", seed=9)
    samples = []
    for _ in range(40):
        sim.advance(0.02)
        samples.append(sim.velocities.copy())
    v = np.concatenate(samples)
    vx = v[:, 0] - v[:, 0].mean()
    kurtosis = np.mean(vx**4) / np.mean(vx**2) ** 2
    assert abs(kurtosis - 3.0) < 0.1, kurtosis
    assert abs(np.mean(v[:, 0] ** 2) / np.mean(v[:, 1] ** 2) - 1.0) < 0.03


def test_momentum_is_conserved_by_collisions_and_kicks():
    # Collisions conserve momentum and the kicks have their mean removed
    # (the driving of Eq. (1) in the paper's convention): the total stays
    # at round-off of the thermal momentum.
    sim = gg.Simulation(preset="fig3", seed=4)
    sim.advance(2.0)
    v = sim.velocities
    thermal = math.sqrt(np.mean(np.sum(v**2, axis=1))) * sim.n
    assert np.linalg.norm(v.sum(axis=0)) < 1e-9 * thermal


def test_a_driven_gas_settles_near_the_mean_field_temperature():
    # Homogeneous driving (delta = 0) at r = 0.9: the paper's Fig. 2 has
    # T_eq / T_mf within a few percent of 1 at N = 1089 (the TC model and
    # correlations raise it by ~5%). The run protocol's verdict must find
    # the window steady; the ratio within [0.95, 1.15].
    report = gg.run(preset="homogeneous", seed=3, t_end=5.0)
    assert report["steady_state"]["stationary"], report["steady_state"]
    assert 0.95 < report["t_ratio"] < 1.15, report["t_ratio"]


def test_a_freely_cooling_gas_follows_haffs_law():
    # Without driving, T(t) = T0 / (1 + t / t0)^2 with 1 / t0 = G_r A sqrt(T0) / 2
    # (Haff's law: Eq. (3) without H_dr), A = (1 - r^2) / 4, exact for a
    # homogeneous gas with Enskog's collision rate. At r = 0.99 the gas stays
    # homogeneous for many decay times: within 3% over two. (At r = 0.9 it
    # leaves the law after about half a decay time, 13% above it at two: the
    # clustering instability of a cooling granular gas.)
    sim = gg.Simulation(preset="homogeneous", seed=6, h_dr=0.0, t0=0.03, r=0.99)
    p = sim.params
    t0 = sim.temperature
    g_r = 2.0 * enskog_collision_frequency(p, 1.0)
    a = (1.0 - p["r"] ** 2) / 4.0
    decay = 2.0 / (g_r * a * math.sqrt(t0))
    for k in (0.5, 1.0, 2.0):
        sim.run_until(k * decay)
        want = t0 / (1.0 + k) ** 2
        assert abs(sim.temperature / want - 1.0) < 0.03, (k, sim.temperature, want)
    assert sim.t_mf is None, "no driving: no steady state"


@pytest.mark.parametrize("delta", [0.0, 1.0])
def test_t_mf_is_eq4(delta):
    # Eq. (4): T_mf = (H_dr / (G_r A))^(2 / (3 - 2 delta)) in units of T_r,
    # with A = (1 - r^2) / 4 (paper's Eq. (3) conventions, written out here).
    sim = gg.Simulation(preset="fig3", delta=delta)
    p = sim.params
    g_r = 2.0 * enskog_collision_frequency(p, 1.0)
    a = (1.0 - p["r"] ** 2) / 4.0
    want = (p["h_dr"] / (g_r * a)) ** (2.0 / (3.0 - 2.0 * delta))
    assert abs(sim.t_mf / want - 1.0) < 1e-9, (sim.t_mf, want)


def test_freud_measures_hendersons_contact_value_on_the_elastic_gas():
    # The pair correlation of hard disks is 0 inside a diameter and jumps to
    # the contact value g(sigma+) = g(nu), Henderson's (1 - 7 nu/16)/(1 - nu)^2
    # = 1.954 at nu = 0.34 (good to ~1% at this density). freud's RDF over
    # 40 configurations, extrapolated linearly from the first three bins of
    # 0.05 sigma above contact to sigma: within 3%.
    import freud

    sim = gg.Simulation(preset="elastic", seed=3)
    sigma = sim.diameter
    rdf = freud.density.RDF(bins=60, r_max=3 * sigma)
    for _ in range(40):
        sim.advance(0.02)
        rdf.compute(gg.freud_system(sim), reset=False)
    r, g = rdf.bin_centers / sigma, rdf.rdf
    first = np.searchsorted(r, 1.0)
    assert np.all(g[:first] == 0), "no pair closer than a diameter"
    slope, intercept = np.polyfit(r[first:first + 3], g[first:first + 3], 1)
    contact = slope + intercept
    want = henderson(sim.params["nu"])
    assert abs(contact / want - 1.0) < 0.03, (contact, want)
