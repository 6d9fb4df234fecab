//! The steady-state window of a gas that runs on without an end (the
//! window's gas), measured as a run measures its own ([`super::run`]): the
//! interval-averaged temperature and the `v_x` of every disk at the run's
//! sample instants `k·dt`, from the first instant after the transient on,
//! tested for stationarity, its transient cut as the run cuts it (the
//! declared fit of what is left, `report::layout_counts`, is the run's α).
//! Its numbers depend on simulated time only, never on how the gas was
//! advanced between instants: a gas measured here up to an instant gives,
//! bit for bit, the temperature, verdict and histogram of `run` with the
//! same parameters,
//! `--sample dt`, `--transient` and `--t-end` at that instant. A gas
//! without a steady state (cooling, undriven) also keeps its scaled
//! distribution, each instant's `v_x` over that instant's rms.

use std::cell::Cell;

use super::dynamics::Dynamics;
use super::run::{HISTOGRAM_BINS, HISTOGRAM_HALF_WIDTH};
use crate::analysis::alpha_method::{LAYOUT_BINS, LAYOUT_RANGE};
use crate::analysis::histogram::{Histogram, Moments, SegmentedHistogram};
use crate::analysis::stationarity::{Stationarity, stationarity};
use crate::physics::Params;

/// The window of one set of parameters, from the last change on.
#[derive(Clone, Debug)]
pub struct LiveWindow<D: Dynamics> {
    /// Sample interval, s (the run's `params.sample_interval()`).
    dt: f64,
    /// Velocity unit v_r, m/s.
    v_r: f64,
    /// The instant the window opens at, s: the first sample instant at or
    /// after the change plus the run's transient.
    opens_at: f64,
    /// Index `k` of the next instant `k·dt`.
    next: u64,
    /// Whether the parameters have a steady state to test for.
    stationary_kind: bool,
    /// Tallies and time at the last instant sampled (`None` before the
    /// window opens).
    last: Option<(D::Tallies, f64)>,
    /// Interval temperatures of the window's samples.
    steady: Vec<f64>,
    /// Their stationarity test and the samples it was made with.
    verdict: Cell<Option<(usize, Option<Stationarity>)>>,
    /// The window's `v_x`, one group per sample, m/s.
    velocities: Option<SegmentedHistogram>,
    /// Without a steady state (a cooling gas): `v_x` over the rms of its
    /// own instant, in the declared method's layout (the scaled
    /// distribution, whose shape a cooling gas keeps while T falls).
    scaled: Option<Histogram>,
}

impl<D: Dynamics> LiveWindow<D> {
    /// The window of `params` (resolved) after a change at `since` s: it
    /// opens `params.transient_time()` later, at an instant of the grid
    /// `k · params.sample_interval()`.
    pub fn new(params: &Params, since: f64) -> Self {
        let dt = params.sample_interval();
        // the run opens its window at its first sample k·dt (k ≥ 1) at or
        // after the transient, within a relative 1e-12 of t_end
        let from = since + params.transient_time() - 1e-12 * params.t_end;
        let mut k = ((from / dt).ceil() as u64).saturating_sub(1).max(1);
        while (k as f64 * dt) < from {
            k += 1;
        }
        LiveWindow {
            dt,
            v_r: params.v_r,
            opens_at: k as f64 * dt,
            next: k,
            stationary_kind: params.is_stationary(),
            last: None,
            steady: Vec::new(),
            verdict: Cell::new(None),
            velocities: None,
            scaled: (!params.is_stationary())
                .then(|| Histogram::new(-LAYOUT_RANGE, LAYOUT_RANGE, LAYOUT_BINS)),
        }
    }

    /// The next instant to sample, s.
    pub fn next_instant(&self) -> f64 {
        self.next as f64 * self.dt
    }

    /// When the window opens, s.
    pub fn opens_at(&self) -> f64 {
        self.opens_at
    }

    /// The last instant sampled inside the window, s (`None` before the
    /// window's first sample).
    pub fn last_sampled(&self) -> Option<f64> {
        (!self.steady.is_empty())
            .then(|| self.last.map(|l| l.1))
            .flatten()
    }

    /// Samples the gas, which must be at [`LiveWindow::next_instant`].
    pub fn sample(&mut self, sim: &D) {
        let now = sim.tallies();
        let t_now = sim.time();
        if let Some((last, last_t)) = self.last {
            let unit = sim.energy_unit();
            let since_last = D::energy_sums(&(now - last));
            self.steady
                .push(since_last.energy_time / ((t_now - last_t) * unit));
            let v_r = self.v_r;
            let segments = self.velocities.get_or_insert_with(|| {
                // its range from the temperature at the window's first
                // sample, as the run's
                let w = HISTOGRAM_HALF_WIDTH * sim.temperature().sqrt() * v_r;
                SegmentedHistogram::new(-w, w, HISTOGRAM_BINS)
            });
            let (h, moments) = segments.start_group();
            for v in sim.velocities() {
                h.add(v[0]);
                moments.add(v[0]);
            }
            if let (Some(scaled), Some(m)) = (&mut self.scaled, moments.summary()) {
                let sd = m.variance.sqrt();
                if sd > 0.0 && sd.is_finite() {
                    for v in sim.velocities() {
                        scaled.add((v[0] - m.mean) / sd);
                    }
                }
            }
        }
        self.last = Some((now, t_now));
        self.next += 1;
    }

    /// Samples in the window so far.
    pub fn samples(&self) -> usize {
        self.steady.len()
    }

    /// The stationarity test of the window's interval temperatures (the
    /// run's); `None` without a steady state or with too few samples.
    /// Made once per number of samples (the window's plot and its status
    /// line both ask for it).
    pub fn verdict(&self) -> Option<Stationarity> {
        if !self.stationary_kind {
            return None;
        }
        match self.verdict.get() {
            Some((n, v)) if n == self.steady.len() => v,
            _ => {
                let v = stationarity(&self.steady);
                self.verdict.set(Some((self.steady.len(), v)));
                v
            }
        }
    }

    /// The window's `v_x` after the transient its test found (all of it
    /// where there is no verdict), as the run keeps it: histogram (m/s),
    /// moments, and the times they cover, s (from the start of the first
    /// sample interval they hold to the last instant sampled).
    pub fn velocities(&self) -> Option<(Histogram, Moments, [f64; 2])> {
        let v = self.velocities.as_ref()?;
        let (h, m, first) = v
            .since(self.verdict().map_or(0, |e| e.transient_samples))
            .or_else(|| v.since(0))?;
        let end = self.last_sampled()?;
        Some((h, m, [self.opens_at + first as f64 * self.dt, end]))
    }

    /// Without a steady state, the distribution of `v_x` over the rms of
    /// each instant since the window opened, in the declared method's
    /// layout ([`crate::analysis::alpha_method::layout_centers`]); `None`
    /// for a gas with a steady state (whose distribution is the run's,
    /// [`LiveWindow::velocities`]).
    pub fn scaled(&self) -> Option<&Histogram> {
        self.scaled.as_ref().filter(|h| h.total() > 0)
    }
}
