//! The simulation flags, defined once and shared by every subcommand that
//! runs the engine.

use clap::Args;

use crate::physics::params::{Equilibration, PRESETS, Params, Preset};

/// Flags that set the parameters of a run. A preset sets a base; every flag
/// given overrides it; what neither sets has the default.
#[derive(Args, Debug, Clone, Default, PartialEq)]
pub struct SimArgs {
    /// Start from a preset named after the paper (`granular-gas presets` lists them);
    /// flags given as well override its values
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Number of disks N [default: 1089]
    #[arg(long, value_name = "N")]
    pub n: Option<usize>,
    /// Area fraction nu = N pi a^2 / L^2, below close packing 0.9069 [default: 0.34]
    #[arg(long, value_name = "NU")]
    pub nu: Option<f64>,
    /// Normal restitution r in [0, 1] [default: 0.9]
    #[arg(long, value_name = "R")]
    pub r: Option<f64>,
    /// Driving exponent delta of Eq. (1): kicks scale as |v|^delta [default: 0]
    #[arg(long, value_name = "DELTA", allow_negative_numbers = true)]
    pub delta: Option<f64>,
    /// Driving rate H_dr of Eq. (2), 1/s; 0 gives a freely cooling gas [default: 1]
    #[arg(long = "h-dr", value_name = "H")]
    pub h_dr: Option<f64>,
    /// Driving frequency f_dr, 1/s: one kick every 1/f_dr seconds [default: 133]
    #[arg(long = "f-dr", value_name = "F")]
    pub f_dr: Option<f64>,
    /// Disk radius a, m [default: 0.001]
    #[arg(long, value_name = "METRES")]
    pub a: Option<f64>,
    /// Disk mass m, kg; sets only the unit of energy [default: 1e-5]
    #[arg(long, value_name = "KG")]
    pub m: Option<f64>,
    /// Reference speed v_r of Eq. (1) and of the temperature unit m v_r^2, m/s [default: 1]
    #[arg(long = "v-r", value_name = "M_PER_S")]
    pub v_r: Option<f64>,
    /// Speed floor of singular driving (delta < 0): kicks use max(|v|, v_floor)^delta, m/s [default: 0.001]
    #[arg(long = "v-floor", value_name = "M_PER_S")]
    pub v_floor: Option<f64>,
    /// TC-model duration t_c, s: collisions within t_c of a partner's last one are elastic; 0 turns it off [default: 1e-5]
    #[arg(long = "t-c", value_name = "SECONDS")]
    pub t_c: Option<f64>,
    /// Seed of the random generator (initial state and kicks) [default: 1]
    #[arg(long, value_name = "SEED")]
    pub seed: Option<u64>,
    /// Starting temperature T0 [default: T_mf where a steady state exists, else 1]
    #[arg(long, value_name = "T")]
    pub t0: Option<f64>,
    /// How the disks leave the start lattice: `events` (elastic event-driven
    /// dynamics for --t-equil, the paper's protocol) or `monte-carlo`
    /// (hard-disk Metropolis sweeps of the positions until the lattice is
    /// forgotten, then --t-equil of events) [default: monte-carlo for N >= 65536 below nu = 0.7, else events]
    #[arg(long, value_name = "METHOD")]
    pub equilibration: Option<Equilibration>,
    /// Elastic, undriven event-driven equilibration before switch-on, s [default: 20 mean free times at T0 after events, 0 after monte-carlo]
    #[arg(long = "t-equil", value_name = "SECONDS")]
    pub t_equil: Option<f64>,
    /// Simulated time after switch-on, s [default: 10, or the preset's]
    #[arg(long = "t-end", value_name = "SECONDS")]
    pub t_end: Option<f64>,
    /// Interval of the temperature trace, s; at most 1e7 samples (t_end/sample, or t_max/sample), about 100 bytes each [default: t_end/1000]
    #[arg(long, value_name = "SECONDS")]
    pub sample: Option<f64>,
    /// Start of the steady-state averages, s after switch-on [default: 5 mean-field relaxation times, at most t_end/2]
    #[arg(long, value_name = "SECONDS")]
    pub transient: Option<f64>,
    /// Extend the run until steady, at most to this time, s after switch-on: where the window at --t-end fails its stationarity test (transient not settled, a drift, or under 50 integrated autocorrelation times), the run goes on in chunks (each 1.5 times as long, or what the correlation time asks) until it passes or reaches this cap [default: the run ends at --t-end]
    #[arg(long = "t-max", value_name = "SECONDS")]
    pub t_max: Option<f64>,
}

/// An unknown preset name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown preset {name:?}; the presets are: {}", Preset::names().join(", "))]
pub struct UnknownPreset {
    /// The name given.
    pub name: String,
}

impl SimArgs {
    /// The parameters these flags ask for (not yet validated).
    pub fn params(&self) -> Result<Params, UnknownPreset> {
        let mut p = match &self.preset {
            Some(name) => Preset::find(name)
                .ok_or_else(|| UnknownPreset { name: name.clone() })?
                .params(),
            None => Params::default(),
        };
        macro_rules! set {
            ($($field:ident),*) => { $( if let Some(v) = self.$field { p.$field = v; } )* };
        }
        set!(
            n, nu, r, delta, h_dr, f_dr, a, m, v_r, v_floor, t_c, seed, t_end
        );
        macro_rules! set_optional {
            ($($field:ident),*) => { $( if self.$field.is_some() { p.$field = self.$field; } )* };
        }
        set_optional!(t0, equilibration, t_equil, sample, transient, t_max);
        Ok(p)
    }
}

impl SimArgs {
    /// The flags given that disagree with `p` (the parameters of a
    /// checkpoint), as readable lines; empty when nothing contradicts.
    pub fn contradictions(&self, p: &Params) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(name) = &self.preset {
            // the preset with the flags given on top of it
            match self.params() {
                Err(_) => out.push(format!("--preset {name}: no such preset")),
                Ok(q) => {
                    if (q.n, q.nu, q.r, q.delta, q.h_dr, q.f_dr, q.t_end)
                        != (p.n, p.nu, p.r, p.delta, p.h_dr, p.f_dr, p.t_end)
                    {
                        out.push(format!("--preset {name} describes another scene"));
                    }
                }
            }
        }
        macro_rules! check {
            ($($field:ident => $flag:literal),*) => { $(
                if let Some(v) = self.$field && v != p.$field {
                    out.push(format!("{} {} (the checkpoint has {})", $flag, v, p.$field));
                }
            )* };
        }
        check!(n => "--n", nu => "--nu", r => "--r", delta => "--delta", h_dr => "--h-dr",
            f_dr => "--f-dr", a => "--a", m => "--m", v_r => "--v-r", v_floor => "--v-floor",
            t_c => "--t-c", seed => "--seed", t_end => "--t-end");
        macro_rules! check_optional {
            ($($field:ident => $flag:literal),*) => { $(
                if let Some(v) = self.$field && Some(v) != p.$field {
                    out.push(format!("{} {} (the checkpoint has {:?})", $flag, v, p.$field));
                }
            )* };
        }
        // A checkpoint holds its run's resolved method; one from before the
        // method was a parameter holds none, and its run used events.
        let theirs = p.equilibration.unwrap_or(Equilibration::Events);
        if let Some(e) = self.equilibration
            && e != theirs
        {
            out.push(format!("--equilibration {e} (the checkpoint has {theirs})"));
        }
        check_optional!(t0 => "--t0", t_equil => "--t-equil", sample => "--sample",
            transient => "--transient", t_max => "--t-max");
        out
    }
}

/// The preset table as text, for `granular-gas presets`.
pub fn preset_table() -> String {
    let mut s = String::new();
    for p in PRESETS {
        s.push_str(&format!("{:<16}{}\n", p.name, p.summary));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_override_presets() {
        let args = SimArgs {
            preset: Some("fig1a".into()),
            r: Some(0.5),
            t0: Some(0.1),
            ..Default::default()
        };
        let p = args.params().unwrap();
        assert_eq!(p.n, 11025);
        assert_eq!(p.r, 0.5);
        assert_eq!(p.t0, Some(0.1));
        assert_eq!(p.f_dr, 67.0);
    }

    #[test]
    fn unknown_preset_names_the_choices() {
        let e = SimArgs {
            preset: Some("fig9".into()),
            ..Default::default()
        }
        .params()
        .unwrap_err();
        assert!(e.to_string().contains("fig1a"));
    }
}
