//! How much work an exact, optimistic sector engine (a design, not built)
//! would do: a study of the sequential engine's events (what
//! `docs/performance.md` reports under "Sector processing").
//!
//! The box's cells are cut into `m × m` sectors. In a window of simulated
//! time each sector processes, in time order, the events of the disks in its
//! own cells and in a halo of `h` cells around them (the halo's events are
//! computed by the owner and by each neighbour whose halo holds them), and
//! what lies beyond the halo it takes from the other sectors' results: in
//! the first pass of a window as it was at the window's start, in pass p as
//! its owner computed it in pass p − 1. Passes repeat until nothing a sector read has changed;
//! then every sector's result is the sequential engine's, bit for bit.
//!
//! Each event reads the 3 × 3 cells around each of its disks' cells (a
//! crossing: around the cell left and the cell entered) and writes the cells
//! of its disks. Within a window, the level of an event in a sector is the
//! largest level of the window's writes to the cells it reads, where a write the
//! sector did not compute counts its owner's level plus one (it arrives one
//! pass later); a sector's own events are final after as many passes as
//! their largest level. Reading cells, not disks, makes the levels an upper
//! bound. The work is counted two ways: every pass re-runs the sector's
//! whole window, or (with snapshots within the window) pass p re-runs from
//! the sector's first own event of level p or more.
//!
//! Beside each, the floor of its cost per collision: the work (re-runs from
//! the first change) times the sequential engine's cost in a gas of the
//! sector's size with its halo, plus one reload of the sector's data per
//! window, over the cost at N = 1089 (all measured in this process).
//! Histories, comparisons and snapshots come on top. Passes are given as
//! the mean over sectors and windows and the largest anywhere. Last, the
//! speed-up two threads can give over one: each pass of each window ends at
//! a barrier, its sectors' work (re-runs from the first change) given out
//! longest first to the less loaded thread; memory bandwidth left out.
//!
//! ```sh
//! cargo run --release --example sector_study -- --n 102400 --sectors 5 --halo 0,2,4,8
//! ```

use clap::Parser;
use granular_gas::experiment::run::{
    Progress, equilibrate_and_switch_on, initial_simulation, resolved,
};
use granular_gas::physics::Simulation;
use granular_gas::physics::engine::{EventKind, EventRecord, EventSink};
use granular_gas::physics::{Params, Preset};

#[derive(Parser)]
struct Args {
    /// Disks of the elastic gas (ν = 0.34, T = 1).
    #[arg(long, default_value_t = 102_400)]
    n: usize,
    /// Collisions per disk recorded after the start.
    #[arg(long, default_value_t = 10.0)]
    collisions_per_disk: f64,
    /// Sectors per side of the box (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "5")]
    sectors: Vec<usize>,
    /// Halo widths, cells (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "0,2,4,8")]
    halo: Vec<usize>,
    /// Window lengths, events per disk (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "0.1,0.25,0.5,1,2")]
    events_per_disk: Vec<f64>,
}

/// One event as the study reads it: time, owner cell, cells read, cells written.
struct Event {
    time: f64,
    cell: usize,
    reads: Vec<usize>,
    writes: [usize; 2],
}

fn main() {
    let args = Args::parse();
    let mut sim = elastic_gas(args.n);
    let k = sim.cells_per_side();
    let mut records: Vec<EventRecord> = Vec::new();
    let target = (args.collisions_per_disk * args.n as f64) as u64;
    let collisions = advance_collisions(&mut sim, target, &mut records);
    drop(sim);
    let events = to_events(&records, k);
    drop(records);
    println!(
        "N = {}, {} cells per side, {} events ({} collisions, {:.2} per disk)\n",
        args.n,
        k,
        events.len(),
        collisions,
        collisions as f64 / args.n as f64
    );
    let small = ns_per_collision(1089);
    println!("sequential engine, this process: {small:.0} ns per collision at N = 1089");
    println!(
        "| disks per sector | halo, cells | events per disk per window | passes (mean, max) | \
         work, whole re-runs | work, re-runs from the first change | cross-sector writes per sector and window | \
         region's ns per collision | reload per event | floor over N = 1089 | 2 threads over 1 |"
    );
    println!("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for &m in &args.sectors {
        for &h in &args.halo {
            // the disks a sector holds with its halo, and what it costs
            // per collision in a gas of that size, in cache
            let side = k as f64 / m as f64;
            let region = (args.n as f64 / (m * m) as f64 * ((side + 2.0 * h as f64) / side).powi(2))
                .round() as usize;
            let cost = ns_per_collision(region);
            let reload = reload_ns(region);
            for &w in &args.events_per_disk {
                let s = study(&events, k, m, h, w * args.n as f64);
                // events per collision in this gas, and the sector's events
                // per window
                let per_window = w * args.n as f64 / (m * m) as f64;
                let reload_per_event = reload / per_window;
                let per_collision = events.len() as f64 / collisions as f64;
                let floor = s.work_partial * cost + reload_per_event * per_collision;
                println!(
                    "| {:.0} | {h} | {w} | {:.2}, {} | {:.2} | {:.2} | {:.1} | {cost:.0} | {reload_per_event:.0} ns | {:.2} | {:.2} |",
                    args.n as f64 / (m * m) as f64,
                    s.mean_passes,
                    s.max_passes,
                    s.work_whole,
                    s.work_partial,
                    s.cross_writes,
                    floor / small,
                    s.two_threads
                );
            }
        }
    }
}

/// The sequential engine's cost per collision in an elastic gas of `n`
/// disks (ν = 0.34, T = 1), ns: the fastest of three stretches of 10⁶
/// collisions after 10⁵.
fn ns_per_collision(n: usize) -> f64 {
    let mut sim = elastic_gas(n);
    let mut advance = |collisions: u64| {
        let clock = std::time::Instant::now();
        let done = advance_collisions(&mut sim, collisions, &mut ());
        clock.elapsed().as_secs_f64() * 1e9 / done as f64
    };
    advance(100_000);
    (0..3)
        .map(|_| advance(1_000_000))
        .fold(f64::INFINITY, f64::min)
}

/// The elastic gas of `n` disks (ν = 0.34, T = 1), equilibrated and
/// switched on as `run` does.
fn elastic_gas(n: usize) -> Simulation {
    let params = resolved(&Params {
        n,
        ..Preset::find("elastic")
            .expect("the elastic preset")
            .params()
    });
    let (mut sim, _) = initial_simulation(&params).expect("a valid gas");
    equilibrate_and_switch_on(&mut sim, &params, &mut |_: Progress| {}).expect("a start");
    sim
}

/// Advances `sim` by at least `collisions` collisions (in stretches that
/// grow by half each), telling `sink` of every event; how many it took.
fn advance_collisions<S: EventSink>(sim: &mut Simulation, collisions: u64, sink: &mut S) -> u64 {
    let first = sim.tallies().counts.collisions;
    let mut step = 1e-4;
    while sim.tallies().counts.collisions - first < collisions {
        let t = sim.time() + step;
        sim.advance_observed(t, sink).expect("an elastic gas runs");
        step *= 1.5;
    }
    sim.tallies().counts.collisions - first
}

/// Time to bring a sector's data into the cache once, ns: a copy of the
/// bytes the engine keeps for `region` disks (182 a disk) from a place in
/// 256 MB that the caches do not hold, the fastest of 20.
fn reload_ns(region: usize) -> f64 {
    let bytes = region * 182;
    let big = vec![1u8; 256 << 20];
    let mut to = vec![0u8; bytes];
    let places = big.len() / bytes;
    (0..20)
        .map(|i| {
            let at = (i * 7919 % places) * bytes;
            let clock = std::time::Instant::now();
            to.copy_from_slice(&big[at..at + bytes]);
            std::hint::black_box(&to);
            clock.elapsed().as_secs_f64() * 1e9
        })
        .fold(f64::INFINITY, f64::min)
}

/// Cell index of column and row `c` (periodic) in a grid of `k × k`.
fn index(c: [i64; 2], k: usize) -> usize {
    let k = k as i64;
    (c[0].rem_euclid(k) * k + c[1].rem_euclid(k)) as usize
}

/// The events' cells read and written; kicks (none in an elastic gas) are
/// left out.
fn to_events(records: &[EventRecord], k: usize) -> Vec<Event> {
    let around = |c: [u16; 2], out: &mut Vec<usize>| {
        for dx in -1..=1 {
            for dy in -1..=1 {
                let q = index([c[0] as i64 + dx, c[1] as i64 + dy], k);
                if !out.contains(&q) {
                    out.push(q);
                }
            }
        }
    };
    let cell = |c: [u16; 2]| index([c[0] as i64, c[1] as i64], k);
    records
        .iter()
        .filter(|r| r.kind != EventKind::Kick)
        .map(|r| {
            let mut reads = Vec::with_capacity(18);
            around(r.cell, &mut reads);
            around(r.other_cell, &mut reads);
            Event {
                time: r.time,
                cell: cell(r.cell),
                reads,
                writes: [cell(r.cell), cell(r.other_cell)],
            }
        })
        .collect()
}

struct Outcome {
    mean_passes: f64,
    max_passes: u32,
    /// Events computed over events, every pass re-running its whole window.
    work_whole: f64,
    /// The same, pass p re-running from the first own event of level ≥ p.
    work_partial: f64,
    cross_writes: f64,
    /// The work on one thread over the time two take, a barrier after each
    /// pass of each window (sectors given out longest first).
    two_threads: f64,
}

/// Time `threads` threads take for jobs of `work`, each job given to the
/// least loaded thread, longest first.
fn makespan(work: &mut [f64], threads: usize) -> f64 {
    work.sort_by(|a, b| b.total_cmp(a));
    let mut load = vec![0.0f64; threads];
    for &w in work.iter() {
        let least = (0..threads)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]))
            .expect("a thread");
        load[least] += w;
    }
    load.into_iter().fold(0.0, f64::max)
}

/// The passes and the work of `m × m` sectors with halos of `h` cells and
/// windows of `per_window` events.
fn study(events: &[Event], k: usize, m: usize, h: usize, per_window: f64) -> Outcome {
    let sector_of = |q: usize| {
        let (x, y) = (q / k, q % k);
        (x * m / k) * m + y * m / k
    };
    // The sectors whose own cells or halo hold each cell.
    assert!(
        k / m >= h,
        "sectors of {} cells are narrower than a halo of {h}",
        k / m
    );
    let h = h as i64;
    let computers: Vec<Vec<usize>> = (0..k * k)
        .map(|q| {
            let (x, y) = ((q / k) as i64, (q % k) as i64);
            let mut v: Vec<usize> = Vec::new();
            for dx in [-h, 0, h] {
                for dy in [-h, 0, h] {
                    let s = sector_of(index([x + dx, y + dy], k));
                    if !v.contains(&s) {
                        v.push(s);
                    }
                }
            }
            v
        })
        .collect();
    let n_sectors = m * m;
    let (t0, t1) = (events[0].time, events[events.len() - 1].time);
    let windows = (events.len() as f64 / per_window).round().max(1.0) as usize;
    let dt = (t1 - t0) / windows as f64;
    // Per cell: the window of its last write and the level each computing
    // sector gave it.
    let mut written: Vec<(usize, Vec<(usize, u32)>)> = vec![(usize::MAX, Vec::new()); k * k];
    let (mut whole, mut partial, mut own_total, mut two_threads) = (0.0, 0.0, 0.0, 0.0);
    let (mut passes_sum, mut passes_n, mut max_passes, mut cross) = (0.0, 0usize, 0u32, 0usize);
    let mut e = 0;
    for w in 0..windows {
        let end = if w + 1 == windows {
            f64::INFINITY
        } else {
            t0 + (w + 1) as f64 * dt
        };
        let mut own_levels: Vec<Vec<u32>> = vec![Vec::new(); n_sectors];
        let mut computed = vec![0usize; n_sectors];
        while e < events.len() && events[e].time < end {
            let ev = &events[e];
            let owner = sector_of(ev.cell);
            let level_in = |s: usize| {
                let mut l = 1;
                for &q in &ev.reads {
                    let (ww, levels) = &written[q];
                    if *ww != w {
                        continue;
                    }
                    let seen = match levels.iter().find(|(c, _)| *c == s) {
                        Some(&(_, v)) => v,
                        None => levels
                            .iter()
                            .find(|(c, _)| *c == sector_of(q))
                            .map_or(1, |&(_, v)| v + 1),
                    };
                    l = l.max(seen);
                }
                l
            };
            let levels: Vec<(usize, u32)> = computers[ev.cell]
                .iter()
                .map(|&s| {
                    computed[s] += 1;
                    (s, level_in(s))
                })
                .collect();
            let own = levels
                .iter()
                .find(|(s, _)| *s == owner)
                .expect("the owner computes")
                .1;
            own_levels[owner].push(own);
            for &q in &ev.writes {
                if sector_of(q) != owner {
                    cross += 1;
                }
                // the cell's other disks keep their writes: a cell's level
                // in a sector is the largest of the window's writes to it
                let earlier = &written[q];
                let v = computers[q]
                    .iter()
                    .map(|&s| {
                        let l = levels
                            .iter()
                            .find(|(c, _)| *c == s)
                            .map_or(own + 1, |&(_, l)| l);
                        let before = match earlier {
                            (ww, old) if *ww == w => {
                                old.iter().find(|(c, _)| *c == s).map_or(0, |&(_, l)| l)
                            }
                            _ => 0,
                        };
                        (s, l.max(before))
                    })
                    .collect();
                written[q] = (w, v);
            }
            e += 1;
        }
        // each pass's work per sector (re-runs from the first change), for
        // the two-thread schedule
        let mut pass_work: Vec<Vec<f64>> = Vec::new();
        for (s, levels) in own_levels.iter().enumerate() {
            let Some(&top) = levels.iter().max() else {
                continue;
            };
            let c = computed[s] as f64;
            whole += top as f64 * c;
            partial += c;
            for p in 1..=top as usize {
                let w = if p == 1 {
                    c
                } else {
                    let first = levels
                        .iter()
                        .position(|&l| l as usize >= p)
                        .expect("a level ≥ p");
                    (levels.len() - first) as f64 / levels.len() as f64 * c
                };
                if p > 1 {
                    partial += w;
                }
                if pass_work.len() < p {
                    pass_work.push(Vec::new());
                }
                pass_work[p - 1].push(w);
            }
            own_total += levels.len() as f64;
            passes_sum += top as f64;
            passes_n += 1;
            max_passes = max_passes.max(top);
        }
        for pass in &mut pass_work {
            two_threads += makespan(pass, 2);
        }
    }
    Outcome {
        two_threads: partial / two_threads,
        mean_passes: passes_sum / passes_n as f64,
        max_passes,
        work_whole: whole / own_total,
        work_partial: partial / own_total,
        cross_writes: cross as f64 / (windows * n_sectors) as f64,
    }
}
