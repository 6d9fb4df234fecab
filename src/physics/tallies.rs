//! What the event-driven engine counts and sums while it runs; a later
//! value minus an earlier one is what happened in between.

/// Counts of everything the engine did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct EventCounts {
    /// Collisions (each pair collision once).
    pub collisions: u64,
    /// Cell crossings.
    pub cell_crossings: u64,
    /// Driving events (each kicks every disk).
    pub kicks: u64,
    /// Stale predictions that reached the top of the queue and were discarded.
    pub stale: u64,
    /// Dissipative collisions the TC model made elastic.
    pub tc_activations: u64,
    /// Times the disks were stored again in cell order (locality).
    #[serde(default)]
    pub reorders: u64,
}

impl EventCounts {
    /// Whether every count of `self` is at most `later`'s: `self` can be
    /// an earlier reading of the same engine.
    pub fn at_most(&self, later: &EventCounts) -> bool {
        self.collisions <= later.collisions
            && self.cell_crossings <= later.cell_crossings
            && self.kicks <= later.kicks
            && self.stale <= later.stale
            && self.tc_activations <= later.tc_activations
            && self.reorders <= later.reorders
    }
}

impl std::ops::Sub for EventCounts {
    type Output = EventCounts;

    /// The events between `earlier` and `self`.
    fn sub(self, earlier: EventCounts) -> EventCounts {
        EventCounts {
            collisions: self.collisions - earlier.collisions,
            cell_crossings: self.cell_crossings - earlier.cell_crossings,
            kicks: self.kicks - earlier.kicks,
            stale: self.stale - earlier.stale,
            tc_activations: self.tc_activations - earlier.tc_activations,
            reorders: self.reorders - earlier.reorders,
        }
    }
}

/// Running sums for the observables, since the engine was built.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tallies {
    /// Event counts.
    pub counts: EventCounts,
    /// Kinetic energy lost in collisions, J (`Σ (m/4)(1 - e²) v_n²`).
    pub dissipated: f64,
    /// Kinetic energy put in by kicks, J.
    pub injected: f64,
    /// Collision virial `Σ |r_ij| (m/2)(1 + e)|v_n|`, J·s (momentum × length).
    pub virial: f64,
    /// Time integral of the kinetic energy, J·s.
    pub energy_time: f64,
    /// Largest overlap at a collision, m.
    pub max_overlap: f64,
}

impl Tallies {
    /// Whether `self` can be an earlier reading of the same engine as
    /// `later`: no count larger, every sum finite, and the sums that only
    /// grow (dissipation, virial, energy-time) no larger. (A kick can take
    /// energy out, so the injected sum may fall.)
    pub fn precedes(&self, later: &Tallies) -> bool {
        let growing = [
            (self.dissipated, later.dissipated),
            (self.virial, later.virial),
            (self.energy_time, later.energy_time),
        ];
        self.counts.at_most(&later.counts)
            && self.injected.is_finite()
            && later.injected.is_finite()
            && growing
                .iter()
                .all(|&(a, b)| a.is_finite() && b.is_finite() && a <= b)
    }
}

impl std::ops::Sub for Tallies {
    type Output = Tallies;

    /// What happened between `earlier` and `self`: counts and sums
    /// subtract; `max_overlap` stays the largest overlap up to `self` (a
    /// running maximum does not subtract).
    fn sub(self, earlier: Tallies) -> Tallies {
        Tallies {
            counts: self.counts - earlier.counts,
            dissipated: self.dissipated - earlier.dissipated,
            injected: self.injected - earlier.injected,
            virial: self.virial - earlier.virial,
            energy_time: self.energy_time - earlier.energy_time,
            max_overlap: self.max_overlap,
        }
    }
}
