//! The simulation thread: owns the engine, applies commands from the window
//! in the order they were sent, advances the gas at the requested speed and
//! publishes snapshots into a [`Mailbox`] (newest wins). It never waits for
//! the window; the window never waits for it. What it runs is a
//! [`Worker`]; what it publishes, [`Snapshot`]s.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::mailbox::Mailbox;
pub use super::snapshot::{EngineSettings, Snapshot, Status, VelocityDistribution};
pub use super::worker::Worker;
use crate::physics::Params;
use crate::physics::live::LiveField;
use crate::picture::ColorMode;

/// What the window asks of the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum SimCommand {
    /// A live parameter ([`LIVE`](crate::physics::live::LIVE)): r, δ or
    /// H_dr, checked against its range; a value outside it is refused with
    /// a message.
    SetLive(LiveField, f64),
    /// Pause or run.
    SetPaused(bool),
    /// Advance by one driving period (or one mean free time) and pause.
    Step,
    /// Start again from these parameters (N, ν, f_dr, seed... take effect);
    /// parameters that fail validation are refused with a message and the
    /// gas runs on.
    Reset(Box<Params>),
    /// Simulated seconds per wall-clock second; `None`: as fast as possible.
    SetSpeed(Option<f64>),
    /// Which per-disk colour data to compute.
    SetColorMode(ColorMode),
    /// Whether to measure the crystalline fraction (the cluster measure)
    /// with every snapshot; it costs one pass of the local hexatic order
    /// over the disks, so it is on only while the window shows it.
    SetClusterMeasure(bool),
    /// Pause on reaching this simulated time, s, with the velocity
    /// distribution remade there (a scripted picture's `--until`: what it
    /// shows is the state at that instant, whatever the wall clock did).
    StopAt(f64),
    /// End the thread.
    Quit,
}

/// The window's ends of the simulation thread.
pub struct SimulationHandle {
    /// Commands to the simulation.
    pub commands: Sender<SimCommand>,
    /// Snapshots from it (newest wins).
    pub snapshots: Arc<Mailbox<Snapshot>>,
    /// Snapshots the window has done with, back to the simulation, which
    /// builds the next one in their memory.
    pub spent: Arc<Mailbox<Snapshot>>,
    thread: Option<JoinHandle<()>>,
}

impl SimulationHandle {
    /// Asks the thread to end and waits for it.
    pub fn stop(&mut self) {
        let _ = self.commands.send(SimCommand::Quit);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for SimulationHandle {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The simulated times of the sides of the compare view, shared between
/// their threads: no side runs more than a slice ahead of the slowest, so
/// the sides show the same moment (and a side that waits leaves its core
/// to the other). A side that is not running counts as infinitely far
/// ahead, so it holds nobody back.
#[derive(Debug)]
pub struct Pace {
    times: Vec<AtomicU64>,
}

impl Pace {
    /// The clock of `sides` sides, none of them running yet.
    pub fn new(sides: usize) -> Arc<Pace> {
        Arc::new(Pace {
            times: (0..sides)
                .map(|_| AtomicU64::new(f64::INFINITY.to_bits()))
                .collect(),
        })
    }

    fn set(&self, side: usize, t: f64) {
        self.times[side].store(t.to_bits(), Ordering::Relaxed);
    }

    /// The earliest time of the sides other than `side` (∞ if none).
    fn slowest_other(&self, side: usize) -> f64 {
        self.times
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != side)
            .map(|(_, t)| f64::from_bits(t.load(Ordering::Relaxed)))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Least time between published snapshots. A snapshot is published only
/// once the window has taken the one before (at most one per drawn frame),
/// or at once after a command.
pub const PUBLISH_EVERY: Duration = Duration::from_millis(15);

/// Starts the simulation thread for `params`.
pub fn spawn(params: Params) -> SimulationHandle {
    spawn_paced(params, None)
}

/// Starts the simulation thread for `params` as side `k` of `pace`
/// (kept within a slice of the other sides' simulated time).
pub fn spawn_paced(params: Params, pace: Option<(Arc<Pace>, usize)>) -> SimulationHandle {
    let (tx, rx) = channel();
    let mailbox = Arc::new(Mailbox::new());
    let spent = Arc::new(Mailbox::new());
    let (out, back) = (Arc::clone(&mailbox), Arc::clone(&spent));
    let thread = std::thread::Builder::new()
        .name("simulation".into())
        .spawn(move || {
            run(params, rx, out, back, pace.as_ref());
            if let Some((pace, k)) = &pace {
                pace.set(*k, f64::INFINITY);
            }
        })
        .expect("the simulation thread starts");
    SimulationHandle {
        commands: tx,
        snapshots: mailbox,
        spent,
        thread: Some(thread),
    }
}

/// The thread's body: commands first, then a slice of simulation, then a
/// snapshot; a panic in the engine becomes a failure shown in the window.
fn run(
    params: Params,
    commands: Receiver<SimCommand>,
    out: Arc<Mailbox<Snapshot>>,
    spent: Arc<Mailbox<Snapshot>>,
    pace: Option<&(Arc<Pace>, usize)>,
) {
    let mut worker = Worker::new(params);
    let mut pending: Option<Snapshot> = None;
    let mut last_publish = Instant::now() - PUBLISH_EVERY;
    // A command has changed what the window should see.
    let mut changed = true;
    let mut last_run = Instant::now();
    let mut first = true;
    loop {
        // 1. every command that has arrived, in order
        loop {
            match commands.try_recv() {
                Ok(c) => {
                    let keep_going = catch_unwind(AssertUnwindSafe(|| worker.apply(c)));
                    match keep_going {
                        Ok(true) => {}
                        Ok(false) => return,
                        Err(p) => worker.fail(panic_message(p)),
                    }
                    pending = None;
                    changed = true;
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        if first {
            first = false;
            if let Err(p) = catch_unwind(AssertUnwindSafe(|| worker.reset())) {
                worker.fail(panic_message(p));
            }
            changed = true;
        }
        // 2. a slice of simulated time (not past the other sides)
        let elapsed = last_run.elapsed();
        last_run = Instant::now();
        if let Some((pace, k)) = pace {
            worker.limit = pace.slowest_other(*k) + worker.slice();
        }
        if worker.is_held() {
            std::thread::sleep(Duration::from_millis(1));
        } else if worker.is_running() {
            if let Err(p) =
                catch_unwind(AssertUnwindSafe(|| worker.run_for(PUBLISH_EVERY, elapsed)))
            {
                worker.fail(panic_message(p));
            }
        } else {
            std::thread::sleep(Duration::from_millis(5));
        }
        // 3. the newest state for the window, once it has taken the last
        let due = last_publish.elapsed() >= PUBLISH_EVERY && out.is_empty();
        if due || changed || pending.is_some() {
            changed = false;
            let snap = match pending.take() {
                Some(s) if !worker.is_running() => Some(s),
                _ => match catch_unwind(AssertUnwindSafe(|| worker.snapshot_into(spent.take()))) {
                    Ok(s) => s,
                    Err(p) => {
                        worker.fail(panic_message(p));
                        Some(worker.failure_snapshot())
                    }
                },
            };
            if let Some(s) = snap
                && let Err(back) = out.try_publish(s)
            {
                pending = Some(back);
            }
            last_publish = Instant::now();
        }
        if let Some((pace, k)) = pace {
            let t = match &worker.sim {
                Some(sim) if worker.is_running() => sim.time(),
                _ => f64::INFINITY,
            };
            pace.set(*k, t);
        }
        if worker.speed.is_some() && worker.is_running() {
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    format!("the simulation crashed: {what}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::worker::tests::small;
    use crate::physics::live::LiveField;
    use crate::picture::ColorMode;

    #[test]
    fn the_thread_publishes_snapshots_and_obeys_commands() {
        let mut h = spawn(small());
        h.commands
            .send(SimCommand::SetLive(LiveField::Restitution, 0.7))
            .unwrap();
        h.commands
            .send(SimCommand::SetColorMode(ColorMode::Speed))
            .unwrap();
        let deadline = Instant::now() + Duration::from_secs(20);
        let mut seen = None;
        while Instant::now() < deadline {
            if let Some(s) = h.snapshots.take()
                && s.params.r == 0.7
                && s.color_mode == ColorMode::Speed
                && s.gas.time > 0.0
            {
                seen = Some(s);
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let s = seen.expect("a snapshot with the change arrived");
        assert_eq!(s.gas.len(), 100);
        assert_eq!(s.color_values.len(), 100);
        assert!(s.temperature.is_finite());
        h.stop();
    }

    #[test]
    fn a_side_held_by_the_pace_does_not_run_past_its_limit() {
        let pace = Pace::new(2);
        assert_eq!(pace.slowest_other(0), f64::INFINITY, "no other side yet");
        pace.set(1, 5.0);
        assert_eq!(pace.slowest_other(0), 5.0);
        assert_eq!(pace.slowest_other(1), f64::INFINITY);
        let mut w = Worker::new(small());
        w.reset();
        let t0 = w.simulation().unwrap().time();
        w.limit = t0 + 0.5 * w.slice();
        for _ in 0..20 {
            w.run_for(Duration::from_millis(5), Duration::from_millis(5));
        }
        let t = w.simulation().unwrap().time();
        assert!(t <= w.limit, "{t} past {}", w.limit);
        assert!(t > t0, "it ran up to the limit");
        assert!(w.is_held());
        w.limit = f64::INFINITY;
        assert!(!w.is_held());
        w.run_for(Duration::from_millis(5), Duration::from_millis(5));
        assert!(w.simulation().unwrap().time() > t);
    }
}
