//! The parameters that can change while the gas runs: the restitution r,
//! the driving exponent δ and the driving rate H_dr. Each is declared once,
//! here: its name, range, unit and meaning. The window's sliders, the
//! `--live NAME=VALUE` flag, the simulation thread's command and
//! [`Params::validate`] all read this table, so they cannot disagree.

use super::params::{ParamError, Params};

/// Which field of [`Params`] a live parameter is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LiveField {
    /// Normal restitution r.
    Restitution,
    /// Driving exponent δ of Eq. (1).
    Delta,
    /// Driving rate H_dr of Eq. (2), 1/s.
    DrivingRate,
}

/// One live parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiveParameter {
    /// The field it sets.
    pub field: LiveField,
    /// Its name in `--live NAME=VALUE` and in messages.
    pub name: &'static str,
    /// Other names `--live` accepts.
    pub aliases: &'static [&'static str],
    /// The command-line flag that sets it at the start of a run.
    pub flag: &'static str,
    /// What it is, for messages.
    pub what: &'static str,
    /// Its symbol on the slider.
    pub symbol: &'static str,
    /// Its unit ("" for a pure number).
    pub unit: &'static str,
    /// The values the physics accepts, inclusive; every value must also be
    /// finite.
    pub allowed: (f64, f64),
    /// How the allowed range reads in messages.
    pub allowed_text: &'static str,
    /// The slider's range (within `allowed`; values outside it can still be
    /// given with `--live`).
    pub slider: (f64, f64),
    /// Whether the slider is logarithmic.
    pub logarithmic: bool,
    /// The slider's step (0: continuous).
    pub step: f64,
    /// What it does, for the slider's tooltip.
    pub help: &'static str,
}

/// The live parameters, in the order the window shows them.
pub const LIVE: [LiveParameter; 3] = [
    LiveParameter {
        field: LiveField::Restitution,
        name: "r",
        aliases: &[],
        flag: "--r",
        what: "restitution r",
        symbol: "r",
        unit: "",
        allowed: (0.0, 1.0),
        allowed_text: "[0, 1]",
        slider: (0.0, 1.0),
        logarithmic: false,
        step: 0.001,
        help: "Restitution: the fraction of the approach speed kept in a collision. \
               1 is elastic, smaller loses more energy.",
    },
    LiveParameter {
        field: LiveField::Delta,
        name: "delta",
        aliases: &[],
        flag: "--delta",
        what: "driving exponent delta",
        symbol: "δ",
        unit: "",
        allowed: (f64::NEG_INFINITY, f64::INFINITY),
        allowed_text: "(-∞, ∞), finite",
        slider: (-1.0, 1.45),
        logarithmic: false,
        step: 0.01,
        help: "Driving exponent: kicks grow like |v|^δ. δ = 0 kicks every disk alike; \
               δ = 1 kicks fast disks harder; δ < 0 favours slow disks. From δ = 1.5 on \
               there is no steady state.",
    },
    LiveParameter {
        field: LiveField::DrivingRate,
        name: "h_dr",
        aliases: &["h-dr"],
        flag: "--h-dr",
        what: "driving rate H_dr",
        symbol: "H_dr",
        unit: "1/s",
        allowed: (0.0, f64::INFINITY),
        allowed_text: "[0, ∞), finite",
        slider: (0.0, 10.0),
        logarithmic: true,
        step: 0.0,
        help: "Driving rate: how much energy the kicks feed in per second. \
               0 lets the gas cool freely.",
    },
];

impl LiveField {
    /// Its entry in [`LIVE`].
    pub fn parameter(self) -> &'static LiveParameter {
        &LIVE[self as usize]
    }

    /// Its value in `p`.
    pub fn get(self, p: &Params) -> f64 {
        match self {
            LiveField::Restitution => p.r,
            LiveField::Delta => p.delta,
            LiveField::DrivingRate => p.h_dr,
        }
    }

    /// Sets it in `p` (unchecked: see [`LiveParameter::check`]).
    pub fn set(self, p: &mut Params, value: f64) {
        match self {
            LiveField::Restitution => p.r = value,
            LiveField::Delta => p.delta = value,
            LiveField::DrivingRate => p.h_dr = value,
        }
    }
}

impl LiveParameter {
    /// The live parameter called `name` (or one of its aliases).
    pub fn find(name: &str) -> Option<&'static LiveParameter> {
        LIVE.iter()
            .find(|p| p.name == name || p.aliases.contains(&name))
    }

    /// The names of all of them, for messages.
    pub fn names() -> Vec<&'static str> {
        LIVE.iter().map(|p| p.name).collect()
    }

    /// Whether `value` is allowed; the error names the value and the range.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        let (lo, hi) = self.allowed;
        if value.is_finite() && lo <= value && value <= hi {
            Ok(())
        } else {
            Err(ParamError {
                flag: self.flag,
                what: self.what,
                value: format!("{value}"),
                allowed: self.allowed_text.into(),
                note: None,
            })
        }
    }

    /// The slider's label: symbol and unit.
    pub fn label(&self) -> String {
        if self.unit.is_empty() {
            self.symbol.to_string()
        } else {
            format!("{} ({})", self.symbol, self.unit)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_indexed_by_its_fields_and_sliders_lie_in_the_allowed_range() {
        for (k, p) in LIVE.iter().enumerate() {
            assert_eq!(p.field as usize, k);
            assert_eq!(p.field.parameter().name, p.name);
            assert!(p.allowed.0 <= p.slider.0 && p.slider.1 <= p.allowed.1);
            assert!(p.check(p.slider.0).is_ok() && p.check(p.slider.1).is_ok());
            assert!(p.check(f64::NAN).is_err());
            let mut q = Params::default();
            p.field.set(&mut q, p.slider.1);
            assert_eq!(p.field.get(&q), p.slider.1);
        }
        assert_eq!(LiveParameter::find("h-dr").unwrap().name, "h_dr");
        assert!(LiveParameter::find("n").is_none());
        let e = LiveParameter::find("r").unwrap().check(1.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "restitution r (--r) = 1.5 is outside the allowed range [0, 1]"
        );
    }
}
