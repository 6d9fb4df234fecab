//! The gas at one instant as a plain record: what a run ends with, what a
//! dump and a trajectory frame hold, and what the window and the snapshot
//! command draw. It carries no engine state (no events, no cells), so
//! every layer above the physics can read and write it.

/// The disks of the periodic square box at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GasState {
    /// Box side L, m.
    pub side: f64,
    /// Disk radius a, m.
    pub radius: f64,
    /// Time after switch-on, s.
    pub time: f64,
    /// Positions in `[0, L)²`, m.
    pub positions: Vec<[f64; 2]>,
    /// Velocities, m/s.
    pub velocities: Vec<[f64; 2]>,
}

impl GasState {
    /// Number of disks.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the record holds no disks.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Disk diameter σ = 2a, m.
    pub fn diameter(&self) -> f64 {
        2.0 * self.radius
    }

    /// Root-mean-square speed `sqrt(<|v|²>)`, m/s (0 without disks).
    pub fn rms_speed(&self) -> f64 {
        let n = self.velocities.len().max(1) as f64;
        (self
            .velocities
            .iter()
            .map(|v| v[0] * v[0] + v[1] * v[1])
            .sum::<f64>()
            / n)
            .sqrt()
    }
}
