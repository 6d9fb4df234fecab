//! Simulation parameters, their validation, and the presets named after the
//! paper's figures.
//!
//! Every physical number of a run lives in [`Params`], in SI units; derived
//! quantities (box side, mean-field temperature, default times) are methods,
//! so the struct holds no state that could contradict itself.

use std::f64::consts::PI;
use std::fmt;

use serde::{Deserialize, Serialize};

use super::disk::Geometry;
use super::live::LIVE;
use super::theory::MeanField;

/// Densest packing of equal disks, `π / (2 sqrt 3) ≈ 0.9069` (triangular lattice).
pub const CLOSE_PACKING: f64 = PI / (2.0 * 1.732_050_807_568_877_2);

/// The box must be at least this many disk diameters wide, so that the 3×3
/// cell neighbourhood holds nine distinct cells and a disk can touch at most
/// one periodic image of another.
pub const MIN_BOX_DIAMETERS: f64 = 3.0;

/// Largest number of disks a run accepts (disk indices are 32-bit and the
/// machine's memory is finite).
pub const MAX_DISKS: usize = 50_000_000;

/// Most cells of the cell list (2²⁷, about 2.7 GB of cell slots): bounds
/// how dilute a box of N disks can be.
pub const MAX_CELLS: f64 = 134_217_728.0;

/// Gases of at least this many disks, below [`MONTE_CARLO_MAX_NU`], start
/// from Monte Carlo sweeps by default: there an event-driven equilibration
/// of 20 mean free times costs more than a second and grows faster than N
/// (the engine's cost per collision rises with N, `docs/performance.md`).
pub const MONTE_CARLO_MIN_DISKS: usize = 65_536;
/// Above this area fraction hard disks order (the fluid–hexatic transition
/// is at ν ≈ 0.70) and sweeps do not carry them away from the lattice, so
/// the default there stays the event-driven equilibration.
pub const MONTE_CARLO_MAX_NU: f64 = 0.7;

/// How the disks leave their start lattice before switch-on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Equilibration {
    /// Elastic, undriven event-driven dynamics for `t_equil` (20 mean free
    /// times by default): the paper's protocol.
    Events,
    /// Hard-disk Metropolis sweeps of the positions until the lattice is
    /// forgotten ([`super::monte_carlo`]), then `t_equil` of events (none by
    /// default). The same equilibrium, sampled without collisions.
    MonteCarlo,
}

impl Equilibration {
    /// Both, with their names on the command line.
    pub const ALL: [(Equilibration, &'static str); 2] = [
        (Equilibration::Events, "events"),
        (Equilibration::MonteCarlo, "monte-carlo"),
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(e, _)| *e == self)
            .map(|(_, n)| *n)
            .expect("listed")
    }
}

impl fmt::Display for Equilibration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Equilibration {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .find(|(_, n)| *n == s)
            .map(|(e, _)| *e)
            .ok_or_else(|| {
                format!("unknown equilibration {s:?}; it is one of: events, monte-carlo")
            })
    }
}

/// The most trace samples a run may hold (`t_end / sample`, or
/// `t_max / sample` for a run that extends until steady): each costs a
/// trace row and a window sample (about 100 bytes), so the bound keeps a
/// run's samples near 1 GB. Checked before anything is built.
pub const MAX_SAMPLES: f64 = 1e7;

/// All parameters of one run. Times in s, lengths in m, speeds in m/s,
/// rates in s⁻¹, mass in kg; temperatures in the paper's units `T = E/(N m v_r²)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Number of disks N (at least 2).
    pub n: usize,
    /// Area fraction ν = N π a² / L², in (0, π/(2√3)).
    pub nu: f64,
    /// Normal restitution r, in [0, 1].
    pub r: f64,
    /// Driving exponent δ of Eq. (1).
    pub delta: f64,
    /// Driving rate H_dr of Eq. (2), s⁻¹; 0 turns driving off (freely cooling gas).
    pub h_dr: f64,
    /// Driving frequency f_dr: a kick every 1/f_dr seconds, s⁻¹.
    pub f_dr: f64,
    /// Disk radius a, m.
    pub a: f64,
    /// Disk mass m, kg. Sets only the unit of energy: every reported
    /// observable is independent of it.
    pub m: f64,
    /// Reference speed v_r of Eq. (1) and of `T_r = m v_r²`, m/s.
    pub v_r: f64,
    /// Regularisation of singular driving (δ < 0): the kick of Eq. (1) uses
    /// `max(|v|, v_floor)^δ`, so a disk at rest gets a finite kick. m/s.
    pub v_floor: f64,
    /// Duration t_c of the TC model, s: a collision is elastic when either
    /// partner collided less than t_c ago. 0 turns the TC model off.
    pub t_c: f64,
    /// Seed of the random generator (initial state and kicks).
    pub seed: u64,
    /// Starting temperature; `None`: T_mf where a steady state exists, else 1.
    pub t0: Option<f64>,
    /// How the lattice start is equilibrated; `None`: Monte Carlo sweeps for
    /// a fluid of at least [`MONTE_CARLO_MIN_DISKS`] disks, else events
    /// ([`Params::equilibration_method`]).
    #[serde(default)]
    pub equilibration: Option<Equilibration>,
    /// Elastic, undriven event-driven equilibration before switch-on, s;
    /// `None`: 20 mean free times at the starting temperature (about 20
    /// collisions per disk) after a lattice start, 0 after Monte Carlo
    /// sweeps.
    pub t_equil: Option<f64>,
    /// Simulated time after switch-on, s.
    pub t_end: f64,
    /// Interval of the temperature trace, s; `None`: t_end / 1000.
    pub sample: Option<f64>,
    /// Start of the steady-state averages, s after switch-on; `None`: five
    /// mean-field relaxation times 5/λ (at most t_end/2) where a steady
    /// state exists, else 0.
    pub transient: Option<f64>,
    /// The cap of a run that extends until steady, s after switch-on:
    /// where the steady-state window at `t_end` fails its stationarity
    /// test (a transient not settled, a drift, or fewer than 50
    /// integrated autocorrelation times), the run goes on in chunks, each at least half
    /// as long again, until the test passes or `t_max` is reached. `None`:
    /// the run ends at `t_end` whatever the test says.
    #[serde(default)]
    pub t_max: Option<f64>,
}

impl Default for Params {
    /// The paper's small system with homogeneous driving (the `homogeneous`
    /// preset).
    fn default() -> Self {
        Params {
            n: 1089,
            nu: 0.34,
            r: 0.9,
            delta: 0.0,
            h_dr: 1.0,
            f_dr: 133.0,
            a: 1e-3,
            m: 1e-5,
            v_r: 1.0,
            v_floor: 1e-3,
            t_c: 1e-5,
            seed: 1,
            t0: None,
            equilibration: None,
            t_equil: None,
            t_end: 10.0,
            sample: None,
            transient: None,
            t_max: None,
        }
    }
}

/// A parameter outside its allowed range.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The command-line flag that sets it, e.g. `--r`.
    pub flag: &'static str,
    /// What it is, e.g. `restitution r`.
    pub what: &'static str,
    /// The offending value as given.
    pub value: String,
    /// The allowed range, e.g. `[0, 1]`.
    pub allowed: String,
    /// Why, where the range alone does not say.
    pub note: Option<String>,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ({}) = {} is outside the allowed range {}",
            self.what, self.flag, self.value, self.allowed
        )?;
        if let Some(note) = &self.note {
            write!(f, ": {note}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ParamError {}

fn error(
    flag: &'static str,
    what: &'static str,
    value: f64,
    allowed: impl Into<String>,
) -> ParamError {
    ParamError {
        flag,
        what,
        value: format!("{value}"),
        allowed: allowed.into(),
        note: None,
    }
}

fn positive(flag: &'static str, what: &'static str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(error(flag, what, v, "(0, ∞), finite"))
    }
}

fn non_negative(flag: &'static str, what: &'static str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(error(flag, what, v, "[0, ∞), finite"))
    }
}

impl Params {
    /// Checks every parameter; the error names the value and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.n < 2 || self.n > MAX_DISKS {
            return Err(ParamError {
                flag: "--n",
                what: "number of disks N",
                value: self.n.to_string(),
                allowed: format!("[2, {MAX_DISKS}]"),
                note: None,
            });
        }
        if !(self.nu.is_finite() && self.nu > 0.0 && self.nu < CLOSE_PACKING) {
            return Err(ParamError {
                note: Some(
                    "disks cannot be packed at or above the triangular close packing π/(2√3)"
                        .into(),
                ),
                ..error(
                    "--nu",
                    "area fraction nu",
                    self.nu,
                    format!("(0, {CLOSE_PACKING:.6}) (open)"),
                )
            });
        }
        // r, delta and H_dr: the ranges the live parameters declare.
        for live in &LIVE {
            live.check(live.field.get(self))?;
        }
        positive("--f-dr", "driving frequency f_dr", self.f_dr)?;
        positive("--a", "disk radius a", self.a)?;
        positive("--m", "disk mass m", self.m)?;
        positive("--v-r", "reference speed v_r", self.v_r)?;
        positive("--v-floor", "driving speed floor v_floor", self.v_floor)?;
        non_negative("--t-c", "TC-model duration t_c", self.t_c)?;
        if let Some(t0) = self.t0 {
            positive("--t0", "starting temperature T0", t0)?;
        }
        if let Some(t) = self.t_equil {
            non_negative("--t-equil", "equilibration time", t)?;
        }
        positive("--t-end", "run time t_end", self.t_end)?;
        if let Some(s) = self.sample
            && !(s.is_finite() && s > 0.0 && s <= self.t_end)
        {
            return Err(error(
                "--sample",
                "trace interval",
                s,
                format!("(0, t_end = {}]", self.t_end),
            ));
        }
        if self.t_end / self.sample_interval() > MAX_SAMPLES {
            return Err(ParamError {
                flag: "--sample",
                what: "trace interval",
                value: self.sample_interval().to_string(),
                allowed: format!(
                    "at least t_end / {MAX_SAMPLES:e} = {:e} s (at most {MAX_SAMPLES:e} trace samples, about 100 bytes each)",
                    self.t_end / MAX_SAMPLES
                ),
                note: Some("a longer --sample or a shorter --t-end".into()),
            });
        }
        if let Some(tr) = self.transient
            && !(tr.is_finite() && tr >= 0.0 && tr < self.t_end)
        {
            return Err(error(
                "--transient",
                "transient",
                tr,
                format!("[0, t_end = {})", self.t_end),
            ));
        }
        if let Some(t) = self.t_max
            && !(t.is_finite() && t >= self.t_end)
        {
            return Err(error(
                "--t-max",
                "cap of the run's extension",
                t,
                format!("[t_end = {}, ∞)", self.t_end),
            ));
        }
        if let Some(t) = self.t_max
            && t / self.sample_interval() > MAX_SAMPLES
        {
            return Err(ParamError {
                flag: "--t-max",
                what: "cap of the run's extension",
                value: t.to_string(),
                allowed: format!(
                    "at most {MAX_SAMPLES:e} trace samples of {} s",
                    self.sample_interval()
                ),
                note: Some("a longer --sample allows a longer cap".into()),
            });
        }
        let diameters = self.side() / (2.0 * self.a);
        if diameters < MIN_BOX_DIAMETERS * (1.0 + 1e-8) {
            let min_n = (MIN_BOX_DIAMETERS * MIN_BOX_DIAMETERS * 4.0 * self.nu / PI * (1.0 + 1e-7))
                .ceil()
                .max(2.0);
            return Err(ParamError {
                flag: "--n",
                what: "number of disks N",
                value: self.n.to_string(),
                allowed: format!("[{min_n}, {MAX_DISKS}] at nu = {}", self.nu),
                note: Some(format!(
                    "the periodic box would be {diameters:.3} disk diameters wide, and the cell list needs more than {MIN_BOX_DIAMETERS}"
                )),
            });
        }
        // The cell list has about one cell per diameter², so a very dilute
        // box needs more cells than memory holds: (L/σ)² = N π / (4 ν).
        let cells = diameters * diameters;
        if cells > MAX_CELLS {
            let min_nu = self.n as f64 * PI / (4.0 * MAX_CELLS);
            return Err(ParamError {
                note: Some(format!(
                    "the box would be {diameters:.0} diameters wide, and its cell list would \
                     need {cells:.2e} cells (one per diameter squared), more than the \
                     {MAX_CELLS:.2e} this program allows in memory; lower --n or raise --nu"
                )),
                ..error(
                    "--nu",
                    "area fraction nu",
                    self.nu,
                    format!("[{min_nu:.3e}, {CLOSE_PACKING:.6}) at N = {}", self.n),
                )
            });
        }
        Ok(())
    }

    /// Side of the periodic square box, `L = sqrt(N π a² / ν)`, m.
    pub fn side(&self) -> f64 {
        (self.n as f64 * PI * self.a * self.a / self.nu).sqrt()
    }

    /// The box and the disks' radius, mass and reference speed.
    pub fn geometry(&self) -> Geometry {
        Geometry {
            side: self.side(),
            radius: self.a,
            mass: self.m,
            v_r: self.v_r,
        }
    }

    /// Number density `n = N / L²`, m⁻².
    pub fn number_density(&self) -> f64 {
        self.nu / (PI * self.a * self.a)
    }

    /// The mean-field coefficients of Eq. (3) for these parameters.
    pub fn mean_field(&self) -> MeanField {
        MeanField::new(self.nu, self.a, self.v_r, self.r, self.h_dr, self.delta)
    }

    /// Whether the driving can have no stable steady state: on, with δ ≥ 3/2.
    pub fn is_runaway_driving(&self) -> bool {
        self.h_dr > 0.0 && self.delta >= 1.5
    }

    /// Whether the run has a stationary state to average over: a driven,
    /// dissipative steady state (δ < 3/2) or the elastic, undriven equilibrium.
    pub fn is_stationary(&self) -> bool {
        self.mean_field().has_steady_state() || (self.r == 1.0 && self.h_dr == 0.0)
    }

    /// Starting temperature: `t0`, else T_mf where it exists, else 1.
    pub fn start_temperature(&self) -> f64 {
        self.t0
            .or_else(|| self.mean_field().steady_temperature())
            .unwrap_or(1.0)
    }

    /// The equilibration used: `equilibration`, else
    /// [`Equilibration::MonteCarlo`] for at least [`MONTE_CARLO_MIN_DISKS`]
    /// disks below ν = [`MONTE_CARLO_MAX_NU`], else [`Equilibration::Events`].
    pub fn equilibration_method(&self) -> Equilibration {
        self.equilibration.unwrap_or(
            if self.n >= MONTE_CARLO_MIN_DISKS && self.nu < MONTE_CARLO_MAX_NU {
                Equilibration::MonteCarlo
            } else {
                Equilibration::Events
            },
        )
    }

    /// Event-driven equilibration time: `t_equil`, else 20 Enskog mean free
    /// times at the starting temperature after a lattice start and none after
    /// Monte Carlo sweeps, s.
    pub fn equilibration_time(&self) -> f64 {
        if self.t_equil.is_none() && self.equilibration_method() == Equilibration::MonteCarlo {
            return 0.0;
        }
        self.t_equil.unwrap_or_else(|| {
            let omega = self
                .mean_field()
                .collision_frequency(self.start_temperature());
            if omega > 0.0 { 20.0 / omega } else { 0.0 }
        })
    }

    /// Trace interval: `sample`, else t_end / 1000, s.
    pub fn sample_interval(&self) -> f64 {
        self.sample.unwrap_or(self.t_end / 1000.0)
    }

    /// Start of the steady-state averages, s after switch-on.
    pub fn transient_time(&self) -> f64 {
        self.transient
            .unwrap_or_else(|| match self.mean_field().relaxation_rate() {
                Some(lambda) => (5.0 / lambda).min(self.t_end / 2.0),
                None => 0.0,
            })
    }

    /// Per-component standard deviation s of the kick noise ξ of Eq. (1).
    ///
    /// Derivation (docs/physics.md): a kick `Δv_i = ξ_i w_i` with
    /// `w_i = |v_i|^δ v_r^{1-δ}`, from which the mean kick `(1/N) Σ_j ξ_j w_j`
    /// is removed to keep the total momentum zero, raises the kinetic energy
    /// on average by `m s² (1 - 1/N) Σ_i w_i²` (the cross term `v_i · Δv_i`
    /// averages to zero). In the paper's units that is
    /// `ΔT = s² (1 - 1/N) <(|v|/v_r)^{2δ}>`, and with the paper's closure
    /// `<(|v|/v_r)^{2δ}> = <|v|²/v_r²>^δ = (2T)^δ` it equals
    /// `s² (1 - 1/N) 2^δ T^δ`. Eq. (2), `ΔT/Δt = H_dr T^δ` with
    /// `Δt = 1/f_dr`, therefore holds with `s² = T_dr / (2^δ (1 - 1/N))`,
    /// `T_dr = H_dr / f_dr`. For δ = 0 and δ = 1 the closure is exact; for a
    /// Maxwellian at other δ the true heating carries a further factor
    /// `Γ(1 + δ)`.
    pub fn kick_std(&self) -> f64 {
        let t_dr = self.h_dr / self.f_dr;
        let n = self.n as f64;
        (t_dr / (2f64.powf(self.delta) * (1.0 - 1.0 / n))).sqrt()
    }
}

/// A named set of parameters from the paper.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Name used on the command line.
    pub name: &'static str,
    /// One line on what it shows.
    pub summary: &'static str,
    n: usize,
    r: f64,
    delta: f64,
    h_dr: f64,
    f_dr: f64,
    t_end: f64,
}

/// The presets, in the order the help text lists them. All at ν = 0.34.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "fig1a",
        summary: "Fig. 1a: N = 11025, δ = 1, r = 0.97 — dense crystalline clusters in a dilute gas",
        n: 11025,
        r: 0.97,
        delta: 1.0,
        h_dr: 1.0,
        f_dr: 67.0,
        t_end: 60.0,
    },
    Preset {
        name: "fig1b",
        summary: "Fig. 1b: N = 11025, δ = 1, r = 0.6 — smaller, less symmetric clusters",
        n: 11025,
        r: 0.6,
        delta: 1.0,
        h_dr: 1.0,
        f_dr: 67.0,
        // T(t) and the crystalline fraction stop drifting after ~180 s
        // (docs/snapshots.md), later than at r = 0.97 (~40 s).
        t_end: 200.0,
    },
    Preset {
        name: "fig3",
        summary: "Fig. 3 inset: N = 1089, δ = 1, r = 0.9 — near-exponential velocity distribution",
        n: 1089,
        r: 0.9,
        delta: 1.0,
        h_dr: 1.0,
        f_dr: 133.0,
        // long enough for the δ = 1 gas's slow fluctuations: shorter runs
        // fall short of the steady temperature (docs/results.md)
        t_end: 400.0,
    },
    Preset {
        name: "homogeneous",
        summary: "homogeneous driving: N = 1089, δ = 0, r = 0.9 — the paper's check values",
        n: 1089,
        r: 0.9,
        delta: 0.0,
        h_dr: 1.0,
        f_dr: 133.0,
        t_end: 10.0,
    },
    Preset {
        name: "negative-delta",
        summary: "δ = -0.5, N = 1089, r = 0.6 — driving that favours slow disks keeps strong dissipation homogeneous",
        n: 1089,
        r: 0.6,
        delta: -0.5,
        h_dr: 1.0,
        f_dr: 133.0,
        t_end: 10.0,
    },
    Preset {
        name: "elastic",
        summary: "elastic hard disks: N = 1089, r = 1, no driving — equilibrium at T = 1",
        n: 1089,
        r: 1.0,
        delta: 0.0,
        h_dr: 0.0,
        f_dr: 133.0,
        t_end: 1.0,
    },
];

impl Preset {
    /// The preset of that name.
    pub fn find(name: &str) -> Option<&'static Preset> {
        PRESETS.iter().find(|p| p.name == name)
    }

    /// The names of all presets, for error messages.
    pub fn names() -> Vec<&'static str> {
        PRESETS.iter().map(|p| p.name).collect()
    }

    /// The preset's parameters; everything it does not set has the default.
    pub fn params(&self) -> Params {
        Params {
            n: self.n,
            r: self.r,
            delta: self.delta,
            h_dr: self.h_dr,
            f_dr: self.f_dr,
            t_end: self.t_end,
            ..Params::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_presets_are_valid() {
        Params::default().validate().unwrap();
        for p in PRESETS {
            p.params()
                .validate()
                .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        }
    }

    #[test]
    fn large_fluids_start_from_monte_carlo_and_the_rest_from_events() {
        let at = |n, nu| Params {
            n,
            nu,
            ..Params::default()
        };
        assert_eq!(at(1089, 0.34).equilibration_method(), Equilibration::Events);
        let large = at(MONTE_CARLO_MIN_DISKS, 0.34);
        assert_eq!(large.equilibration_method(), Equilibration::MonteCarlo);
        assert_eq!(large.equilibration_time(), 0.0);
        let more = Params {
            t_equil: Some(0.5),
            ..large.clone()
        };
        assert_eq!(more.equilibration_time(), 0.5);
        assert_eq!(
            at(MONTE_CARLO_MIN_DISKS, 0.75).equilibration_method(),
            Equilibration::Events
        );
        let asked = Params {
            equilibration: Some(Equilibration::Events),
            ..large
        };
        assert!(asked.equilibration_time() > 0.0);
        for (e, name) in Equilibration::ALL {
            assert_eq!(name.parse::<Equilibration>(), Ok(e));
            assert_eq!(e.to_string(), name);
        }
        assert!("melt".parse::<Equilibration>().is_err());
    }

    #[test]
    fn close_packing_constant() {
        assert!((CLOSE_PACKING - 0.906_899_682).abs() < 1e-9);
    }

    #[test]
    fn kick_variance_reproduces_eq2_at_delta_one() {
        let p = Preset::find("fig3").unwrap().params();
        let s = p.kick_std();
        // s^2 (1 - 1/N) 2 T f_dr = H_dr T
        let lhs = s * s * (1.0 - 1.0 / p.n as f64) * 2.0 * p.f_dr;
        assert!((lhs - p.h_dr).abs() < 1e-12);
    }
}
