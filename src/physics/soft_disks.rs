//! A time-stepped soft-disk integrator: the method most granular codes use
//! (discrete element method), here only as the comparison that
//! `granular-gas tradeoff` sets against the event-driven engine.
//!
//! Disks overlap by `δ = σ - d` when their centres are `d < σ` apart and then
//! feel the linear spring-dashpot force (normal only: smooth disks, no
//! rotation, no friction)
//!
//! `F_i = (k δ - γ v_n) n`, `n = (r_i - r_j)/d`, `v_n = (v_i - v_j)·n`,
//!
//! and `F_j = -F_i`. For the overlap this is a damped oscillator with the
//! reduced mass `m/2`: `δ'' + 2η δ' + ω₀² δ = 0`, `ω₀² = 2k/m`, `η = γ/m`.
//! A contact lasts `t_contact = π/ω` with `ω = sqrt(ω₀² - η²)` and ends with
//! the normal restitution `e = exp(-η t_contact)`. Given `e = r` and a
//! contact duration, [`SpringDashpot::from_restitution`] solves for `k` and
//! `γ`: `η = -ln(r)/t_contact`, `k = (m/2)(ω² + η²)`, `γ = m η`. The force is
//! not clamped at zero, so the brief pull at the end of a contact is part of
//! the model (the restitution formula assumes it).
//!
//! Integration: velocity Verlet, the dashpot evaluated with the half-step
//! velocity (as LAMMPS does for granular pair styles); pairs are found
//! afresh each step in a cell list with cells of at least one diameter.
//! Kicks of the driving (the engine's [`Driving`], the same Eq. (1) and
//! momentum convention) fall on step boundaries: the step is shortened so
//! that a whole number of steps fits one driving period.
//!
//! Failures are detected, not suffered ([`SoftError`]): a disk moving more
//! than a quarter diameter in one step (contacts can be jumped over), two
//! centres closer than half a diameter (the disks are passing through each
//! other), or an energy that is not finite or over the runaway limit.

use rand_pcg::Pcg64Mcg;
use thiserror::Error;

use super::disk::Geometry;
use super::driving::Driving;
use super::settings::Settings;

/// A disk may move at most this fraction of a diameter in one step.
pub const MAX_STEP_DIAMETERS: f64 = 0.25;
/// Centres closer than this fraction of a diameter: the disks pass through.
pub const PASS_THROUGH_DIAMETERS: f64 = 0.5;

/// The linear spring-dashpot contact law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringDashpot {
    /// Spring constant k, N/m.
    pub stiffness: f64,
    /// Dashpot coefficient γ, kg/s.
    pub damping: f64,
}

impl SpringDashpot {
    /// The law with normal restitution `r ∈ (0, 1]` and contact duration
    /// `t_contact` (s) for disks of mass `mass` (kg). `None` for `r ≤ 0`
    /// (no finite dashpot stops a contact dead) or a non-positive duration.
    pub fn from_restitution(r: f64, t_contact: f64, mass: f64) -> Option<Self> {
        if !(r > 0.0 && r <= 1.0 && t_contact > 0.0 && t_contact.is_finite() && mass > 0.0) {
            return None;
        }
        let eta = -r.ln() / t_contact;
        let omega = std::f64::consts::PI / t_contact;
        Some(SpringDashpot {
            stiffness: 0.5 * mass * (omega * omega + eta * eta),
            damping: mass * eta,
        })
    }

    /// Contact duration `π/ω`, s, for disks of mass `mass`.
    pub fn contact_duration(&self, mass: f64) -> f64 {
        let omega0_sq = 2.0 * self.stiffness / mass;
        let eta = self.damping / mass;
        std::f64::consts::PI / (omega0_sq - eta * eta).sqrt()
    }

    /// Normal restitution `exp(-η t_contact)` of the exact dynamics.
    pub fn restitution(&self, mass: f64) -> f64 {
        (-(self.damping / mass) * self.contact_duration(mass)).exp()
    }
}

/// Why a soft-disk run had to stop.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SoftError {
    /// A disk moved too far in one step.
    #[error(
        "soft disks: at t = {time:.6} s a disk moved {moved:.3} diameters in one step of \
         {dt:.3e} s (at most {MAX_STEP_DIAMETERS} allowed): contacts can be jumped over; \
         shorten the time step"
    )]
    StepTooLong {
        /// Simulated time, s.
        time: f64,
        /// Largest displacement in the step, diameters.
        moved: f64,
        /// Time step, s.
        dt: f64,
    },
    /// Two disks overlap so far that they are passing through each other.
    #[error(
        "soft disks: at t = {time:.6} s two centres came within {distance:.3} diameters \
         (less than {PASS_THROUGH_DIAMETERS}): the disks are passing through each other; the \
         time step ({dt:.3e} s) is too long for the stiffness or the springs are too soft"
    )]
    PassThrough {
        /// Simulated time, s.
        time: f64,
        /// Centre distance, diameters.
        distance: f64,
        /// Time step, s.
        dt: f64,
    },
    /// The energy blew up.
    #[error(
        "soft disks: at t = {time:.6} s the temperature T = {temperature:.3e} exceeds the \
         limit {limit:.3e} or is not finite: the integration is unstable (time step {dt:.3e} s \
         against a contact duration of {t_contact:.3e} s) or the driving runs away"
    )]
    Blowup {
        /// Simulated time, s.
        time: f64,
        /// Temperature (paper's units).
        temperature: f64,
        /// The limit.
        limit: f64,
        /// Time step, s.
        dt: f64,
        /// Contact duration, s.
        t_contact: f64,
    },
}

/// Running sums of a soft-disk run, J and J·s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SoftTallies {
    /// Steps taken.
    pub steps: u64,
    /// Contacts begun (pairs that came into overlap): the collisions.
    pub contacts: u64,
    /// Energy removed by the dashpots, J.
    pub dissipated: f64,
    /// Energy put in by kicks, J.
    pub injected: f64,
    /// Time integral of the kinetic energy, J·s.
    pub energy_time: f64,
    /// Largest overlap seen, m.
    pub max_overlap: f64,
    /// Kicks.
    pub kicks: u64,
}

impl std::ops::Sub for SoftTallies {
    type Output = SoftTallies;

    /// What happened between `earlier` and `self`: counts and sums
    /// subtract; `max_overlap` stays the largest overlap up to `self`.
    fn sub(self, earlier: SoftTallies) -> SoftTallies {
        SoftTallies {
            steps: self.steps - earlier.steps,
            contacts: self.contacts - earlier.contacts,
            dissipated: self.dissipated - earlier.dissipated,
            injected: self.injected - earlier.injected,
            energy_time: self.energy_time - earlier.energy_time,
            max_overlap: self.max_overlap,
            kicks: self.kicks - earlier.kicks,
        }
    }
}

/// N soft disks in a periodic square box, integrated with a fixed step.
pub struct SoftDisks {
    geometry: Geometry,
    law: SpringDashpot,
    dt: f64,
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
    force: Vec<[f64; 2]>,
    /// Pairs in contact after the last force evaluation, as `i * n + j`.
    touching: Vec<u64>,
    touching_before: Vec<u64>,
    time: f64,
    steps_since_origin: u64,
    driving: Option<Driving>,
    steps_per_kick: u64,
    restitution_on: bool,
    rng: Pcg64Mcg,
    tallies: SoftTallies,
    potential: f64,
    /// Kinetic energy at the end of the last step, J.
    kinetic: f64,
    runaway_limit: f64,
    cells_per_side: usize,
    cell_start: Vec<u32>,
    cell_members: Vec<u32>,
    /// Scratch: the next free slot of each cell while binning.
    cell_fill: Vec<u32>,
    kick_buffer: Vec<[f64; 2]>,
}

impl SoftDisks {
    /// Disks at `positions` (m) with `velocities` (m/s) at time 0, elastic
    /// springs (`law` with its dashpot off until [`SoftDisks::switch_on`])
    /// and a requested step `dt` (s). Panics on fewer than two disks or a box
    /// under three diameters.
    pub fn new(
        geometry: Geometry,
        law: SpringDashpot,
        dt: f64,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        rng: Pcg64Mcg,
    ) -> Self {
        assert_eq!(positions.len(), velocities.len());
        assert!(positions.len() >= 2 && dt > 0.0);
        let sigma = 2.0 * geometry.radius;
        let cells_per_side = (geometry.side / sigma).floor() as usize;
        assert!(cells_per_side >= 3, "box under three diameters");
        let n = positions.len();
        let mut s = SoftDisks {
            geometry,
            law,
            dt,
            pos: positions.to_vec(),
            vel: velocities.to_vec(),
            force: vec![[0.0; 2]; n],
            touching: Vec::new(),
            touching_before: Vec::new(),
            time: 0.0,
            steps_since_origin: 0,
            driving: None,
            steps_per_kick: 0,
            restitution_on: false,
            rng,
            tallies: SoftTallies::default(),
            potential: 0.0,
            kinetic: 0.0,
            runaway_limit: f64::INFINITY,
            cells_per_side,
            cell_start: vec![0; cells_per_side * cells_per_side + 1],
            cell_members: vec![0; n],
            cell_fill: vec![0; cells_per_side * cells_per_side + 1],
            kick_buffer: Vec::with_capacity(n),
        };
        s.compute_forces();
        s.touching_before = s.touching.clone();
        s.kinetic = s.kinetic_energy();
        s
    }

    /// Switches on the dashpot, the driving and the runaway limit of
    /// `settings` and restarts the clock at 0 (the paper's protocol). The
    /// step is shortened so that a whole number of steps fits one driving
    /// period. The restitution is the contact law's, fixed with its
    /// stiffness when the disks were made (`settings.restitution` must
    /// agree); soft disks need no TC model (a contact lasts its duration,
    /// so collisions cannot pile up at one instant) and ignore `t_c`.
    pub fn switch_on(&mut self, settings: &Settings) {
        debug_assert!(
            (self.law.restitution(self.geometry.mass) - settings.restitution).abs() < 1e-9,
            "the contact law's restitution differs from the settings'"
        );
        self.restitution_on = true;
        self.runaway_limit = settings.runaway_limit;
        let driving = settings.driving;
        self.driving = driving;
        if let Some(d) = driving {
            self.steps_per_kick = (d.period / self.dt).ceil().max(1.0) as u64;
            self.dt = d.period / self.steps_per_kick as f64;
        }
        self.time = 0.0;
        self.steps_since_origin = 0;
        self.tallies = SoftTallies::default();
        self.compute_forces();
    }

    /// The time step in use, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Velocities, m/s.
    pub fn velocities(&self) -> &[[f64; 2]] {
        &self.vel
    }

    /// Positions in `[0, L)²`, m.
    pub fn positions(&self) -> &[[f64; 2]] {
        &self.pos
    }

    /// Geometry and units.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    /// Running sums since switch-on.
    pub fn tallies(&self) -> SoftTallies {
        self.tallies
    }

    /// Kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.geometry.mass
            * self
                .vel
                .iter()
                .map(|v| v[0] * v[0] + v[1] * v[1])
                .sum::<f64>()
    }

    /// Elastic energy stored in the springs, J.
    pub fn potential_energy(&self) -> f64 {
        self.potential
    }

    /// Temperature from the kinetic energy, `E / (N m v_r²)`.
    pub fn temperature(&self) -> f64 {
        self.kinetic_energy() / self.energy_unit()
    }

    /// `N m v_r²`, J.
    pub fn energy_unit(&self) -> f64 {
        let g = self.geometry;
        self.pos.len() as f64 * g.mass * g.v_r * g.v_r
    }

    /// Total momentum, kg·m/s.
    pub fn momentum(&self) -> [f64; 2] {
        let s = self
            .vel
            .iter()
            .fold([0.0, 0.0], |a, v| [a[0] + v[0], a[1] + v[1]]);
        [s[0] * self.geometry.mass, s[1] * self.geometry.mass]
    }

    /// Advances by whole steps until the clock reaches `t_stop` (s).
    pub fn advance_to(&mut self, t_stop: f64) -> Result<(), SoftError> {
        while self.time < t_stop - 1e-9 * self.dt {
            self.step()?;
        }
        Ok(())
    }

    /// One velocity-Verlet step, then a kick if one falls due.
    fn step(&mut self) -> Result<(), SoftError> {
        let dt = self.dt;
        let inv_m = 1.0 / self.geometry.mass;
        let l = self.geometry.side;
        let sigma = 2.0 * self.geometry.radius;
        // The kinetic energy after the previous step (and its kick, if any).
        let e_before = self.kinetic;
        let mut max_v2 = 0.0f64;
        for ((p, v), f) in self.pos.iter_mut().zip(&mut self.vel).zip(&self.force) {
            v[0] += 0.5 * dt * f[0] * inv_m;
            v[1] += 0.5 * dt * f[1] * inv_m;
            max_v2 = max_v2.max(v[0] * v[0] + v[1] * v[1]);
            p[0] = (p[0] + v[0] * dt).rem_euclid(l);
            p[1] = (p[1] + v[1] * dt).rem_euclid(l);
        }
        let moved = max_v2.sqrt() * dt / sigma;
        if moved > MAX_STEP_DIAMETERS || moved.is_nan() {
            return Err(SoftError::StepTooLong {
                time: self.time,
                moved,
                dt,
            });
        }
        let closest = self.compute_forces();
        for (v, f) in self.vel.iter_mut().zip(&self.force) {
            v[0] += 0.5 * dt * f[0] * inv_m;
            v[1] += 0.5 * dt * f[1] * inv_m;
        }
        self.time += dt;
        self.steps_since_origin += 1;
        self.tallies.steps += 1;
        let e_after = self.kinetic_energy();
        self.kinetic = e_after;
        self.tallies.energy_time += 0.5 * (e_before + e_after) * dt;
        if closest < PASS_THROUGH_DIAMETERS * sigma {
            return Err(SoftError::PassThrough {
                time: self.time,
                distance: closest / sigma,
                dt,
            });
        }
        if let Some(d) = self.driving
            && self.steps_since_origin.is_multiple_of(self.steps_per_kick)
        {
            self.time = self.steps_since_origin as f64 * d.period / self.steps_per_kick as f64;
            let mut buffer = std::mem::take(&mut self.kick_buffer);
            d.draw(self.vel.iter().copied(), &mut self.rng, &mut buffer);
            let mut gained = 0.0;
            for (v, k) in self.vel.iter_mut().zip(&buffer) {
                gained += 2.0 * (v[0] * k[0] + v[1] * k[1]) + k[0] * k[0] + k[1] * k[1];
                v[0] += k[0];
                v[1] += k[1];
            }
            self.kick_buffer = buffer;
            self.tallies.injected += 0.5 * self.geometry.mass * gained;
            self.tallies.kicks += 1;
            self.kinetic = self.kinetic_energy();
            // The dashpot of the next half step uses the kicked velocities.
            self.compute_forces();
        }
        let t = self.kinetic / self.energy_unit();
        if !(t.is_finite() && t <= self.runaway_limit) {
            return Err(SoftError::Blowup {
                time: self.time,
                temperature: t,
                limit: self.runaway_limit,
                dt,
                t_contact: self.law.contact_duration(self.geometry.mass),
            });
        }
        Ok(())
    }

    /// Bins the disks into cells (counting sort).
    fn bin(&mut self) {
        let k = self.cells_per_side;
        let cell_side = self.geometry.side / k as f64;
        let cell_of = |p: &[f64; 2]| {
            let cx = ((p[0] / cell_side) as usize).min(k - 1);
            let cy = ((p[1] / cell_side) as usize).min(k - 1);
            cy * k + cx
        };
        self.cell_start.iter_mut().for_each(|c| *c = 0);
        for p in &self.pos {
            self.cell_start[cell_of(p) + 1] += 1;
        }
        for c in 1..self.cell_start.len() {
            self.cell_start[c] += self.cell_start[c - 1];
        }
        self.cell_fill.copy_from_slice(&self.cell_start);
        for (i, p) in self.pos.iter().enumerate() {
            let c = cell_of(p);
            self.cell_members[self.cell_fill[c] as usize] = i as u32;
            self.cell_fill[c] += 1;
        }
    }

    /// Contact forces at the current positions, with the dashpot on the
    /// current velocities; also the dissipated power over the step, the
    /// spring energy and new contacts. Returns the smallest centre distance
    /// among touching pairs (m; ∞ without contacts).
    fn compute_forces(&mut self) -> f64 {
        self.bin();
        let k = self.cells_per_side;
        let n = self.pos.len() as u64;
        let l = self.geometry.side;
        let sigma = 2.0 * self.geometry.radius;
        let sigma2 = sigma * sigma;
        let stiffness = self.law.stiffness;
        let damping = if self.restitution_on {
            self.law.damping
        } else {
            0.0
        };
        self.force.iter_mut().for_each(|f| *f = [0.0; 2]);
        std::mem::swap(&mut self.touching, &mut self.touching_before);
        self.touching.clear();
        let mut potential = 0.0;
        let mut power = 0.0;
        let mut closest2 = f64::INFINITY;
        let mut max_overlap = self.tallies.max_overlap;
        const HALF: [(isize, isize); 5] = [(0, 0), (1, 0), (1, 1), (0, 1), (-1, 1)];
        for cy in 0..k {
            for cx in 0..k {
                let c = cy * k + cx;
                let mine = &self.cell_members
                    [self.cell_start[c] as usize..self.cell_start[c + 1] as usize];
                for (ox, oy) in HALF {
                    let nx = (cx as isize + ox).rem_euclid(k as isize) as usize;
                    let ny = (cy as isize + oy).rem_euclid(k as isize) as usize;
                    let o = ny * k + nx;
                    let theirs = &self.cell_members
                        [self.cell_start[o] as usize..self.cell_start[o + 1] as usize];
                    for (a, &i) in mine.iter().enumerate() {
                        let from = if o == c { a + 1 } else { 0 };
                        for &j in &theirs[from..] {
                            let (i, j) = (i as usize, j as usize);
                            let mut dx = self.pos[i][0] - self.pos[j][0];
                            let mut dy = self.pos[i][1] - self.pos[j][1];
                            dx -= l * (dx / l).round();
                            dy -= l * (dy / l).round();
                            let d2 = dx * dx + dy * dy;
                            if d2 >= sigma2 {
                                continue;
                            }
                            closest2 = closest2.min(d2);
                            let d = d2.sqrt();
                            let (nx, ny) = (dx / d, dy / d);
                            let overlap = sigma - d;
                            max_overlap = max_overlap.max(overlap);
                            let vn = (self.vel[i][0] - self.vel[j][0]) * nx
                                + (self.vel[i][1] - self.vel[j][1]) * ny;
                            let f = stiffness * overlap - damping * vn;
                            self.force[i][0] += f * nx;
                            self.force[i][1] += f * ny;
                            self.force[j][0] -= f * nx;
                            self.force[j][1] -= f * ny;
                            potential += 0.5 * stiffness * overlap * overlap;
                            power += damping * vn * vn;
                            let (a, b) = (i.min(j) as u64, i.max(j) as u64);
                            self.touching.push(a * n + b);
                        }
                    }
                }
            }
        }
        self.touching.sort_unstable();
        let new = self
            .touching
            .iter()
            .filter(|p| self.touching_before.binary_search(p).is_err())
            .count();
        self.tallies.contacts += new as u64;
        self.tallies.dissipated += power * self.dt;
        self.tallies.max_overlap = max_overlap;
        self.potential = potential;
        closest2.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn pair(r: f64, steps_per_contact: f64) -> (SoftDisks, f64) {
        let g = Geometry {
            side: 10.0,
            radius: 0.5,
            mass: 1.0,
            v_r: 1.0,
        };
        let t_contact = 0.01;
        let law = SpringDashpot::from_restitution(r, t_contact, g.mass).unwrap();
        let mut s = SoftDisks::new(
            g,
            law,
            t_contact / steps_per_contact,
            &[[3.0, 5.0], [5.0, 5.0]],
            &[[0.5, 0.0], [-0.5, 0.0]],
            Pcg64Mcg::seed_from_u64(1),
        );
        s.switch_on(&Settings {
            restitution: r,
            ..Settings::ELASTIC
        });
        (s, t_contact)
    }

    #[test]
    fn law_has_the_asked_restitution_and_duration() {
        let law = SpringDashpot::from_restitution(0.7, 2e-4, 3e-6).unwrap();
        assert!((law.restitution(3e-6) - 0.7).abs() < 1e-12);
        assert!((law.contact_duration(3e-6) - 2e-4).abs() < 1e-16);
        assert!(SpringDashpot::from_restitution(0.0, 1e-4, 1.0).is_none());
        assert!(SpringDashpot::from_restitution(1.2, 1e-4, 1.0).is_none());
    }

    #[test]
    fn a_resolved_binary_collision_has_the_exact_restitution() {
        // the exact dynamics of the overlap give e = r; 100 steps per
        // contact resolve it to well under 1%
        let (mut s, _) = pair(0.8, 100.0);
        s.advance_to(3.0).unwrap();
        let v = s.velocities();
        let e = (v[1][0] - v[0][0]) / 1.0;
        assert!((e - 0.8).abs() < 0.008, "e = {e}");
        assert_eq!(s.tallies().contacts, 1);
        let p = s.momentum();
        assert!(p[0].abs() < 1e-14 && p[1].abs() < 1e-14);
    }

    #[test]
    fn a_step_as_long_as_the_contact_is_caught() {
        // one step per contact: the disks overlap by far more than half a
        // diameter in one step, or the energy jumps
        let (mut s, _) = pair(0.8, 0.5);
        let err = s.advance_to(3.0).unwrap_err();
        assert!(
            matches!(
                err,
                SoftError::PassThrough { .. } | SoftError::StepTooLong { .. }
            ),
            "{err}"
        );
    }
}
