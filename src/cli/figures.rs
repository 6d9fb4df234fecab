//! `granular-gas figures`: the paper's measurements as ensembles, fits and
//! charts, resumable and splittable into shards.

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::Failure;
use crate::figures::ensemble::{self, EnsembleError, RunRecord, Steadiness};
use crate::figures::output;
use crate::figures::plan::{self, Budget, FigurePlan};

/// Flags of `granular-gas figures`.
#[derive(Args, Debug)]
pub struct FiguresArgs {
    /// Folder for the figures (NAME.csv, NAME.json, NAME.png) and the runs (runs/)
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Make only this figure (fig2, fig3, fig3-inset, alpha-r02, relaxation, nu-scaling,
    /// alpha-window, alpha-range, cluster-lifetime, cluster-shape, states, runaway, v-floor)
    #[arg(long, value_name = "NAME")]
    only: Option<String>,
    /// Runs per point (default: 8 at N = 1089 and 2 at N = 11025, each steady-state run extending
    /// itself up to 10 times its planned length and at least to 100 s at N = 1089, up to 3 times at
    /// N = 11025, where the condensing δ = 1 runs are not extended and are listed as not steady,
    /// and cluster-shape's coarsened states are not run: about 25 minutes on 2 cores; with
    /// K, K everywhere, each up to 10 times, the condensing δ = 1 runs at N = 11025 to 500 s and
    /// the coarsened states with K/2 runs: --runs 8 takes 10-12 hours on 2 cores); at most 10000
    #[arg(long, value_name = "K", conflicts_with = "full")]
    runs: Option<usize>,
    /// The paper's statistics: 1000 runs per point at N = 1089, 200 at N = 11025
    #[arg(long)]
    full: bool,
    /// Follow the condensing δ = 1 gases at N = 11025 until their test passes or S seconds
    /// (default: not extended in the default budget, 500 s with --runs or --full); with it,
    /// cluster-shape also measures the coarsened states. Each such run may take up to about
    /// 1.4 s of CPU per simulated second
    #[arg(
        long,
        value_name = "S",
        conflicts_with = "smoke",
        allow_negative_numbers = true
    )]
    condensing_cap: Option<f64>,
    /// Run only shard I of N (runs whose index is I modulo N), for cluster job arrays;
    /// default from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when set
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Tiny ensembles (one run of 400 disks per point, a few seconds each) to
    /// check the pipeline; the numbers mean nothing
    #[arg(long, conflicts_with_all = ["full", "runs"])]
    smoke: bool,
    /// Run nothing: check that every run is present exactly once and make the figures
    #[arg(long, conflicts_with = "shard")]
    merge: bool,
}

fn parse_shard(s: &str) -> Result<(usize, usize), Failure> {
    let bad = || {
        Failure::Input(format!(
            "--shard {s:?}: expected I/N with 0 <= I < N, e.g. 0/4"
        ))
    };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The shard from the flag, else from Slurm's array variables.
fn shard(a: &FiguresArgs) -> Result<Option<(usize, usize)>, Failure> {
    if let Some(s) = &a.shard {
        return parse_shard(s).map(Some);
    }
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(id), Ok(n)) if !a.merge => {
            // arrays may start above 0 and step: shard = (id - min) / step
            let num = |v: &str| std::env::var(v).ok().and_then(|s| s.parse::<usize>().ok());
            let min = num("SLURM_ARRAY_TASK_MIN").unwrap_or(0);
            let step = num("SLURM_ARRAY_TASK_STEP").unwrap_or(1).max(1);
            let i = id
                .parse::<usize>()
                .ok()
                .and_then(|v| v.checked_sub(min))
                .map_or_else(|| id.clone(), |d| (d / step).to_string());
            parse_shard(&format!("{i}/{n}")).map(Some).map_err(|_| {
                Failure::Input(format!(
                    "SLURM_ARRAY_TASK_ID = {id} with SLURM_ARRAY_TASK_COUNT = {n} is no shard I/N \
                     (a resubmission of some indices only?): give the shard explicitly, \
                     --shard $SLURM_ARRAY_TASK_ID/N with the N of the whole array"
                ))
            })
        }
        _ => Ok(None),
    }
}

impl From<EnsembleError> for Failure {
    fn from(e: EnsembleError) -> Self {
        match e {
            EnsembleError::Run { .. } => Failure::Stopped(e.to_string()),
            other => Failure::Input(other.to_string()),
        }
    }
}

/// Most runs per point `--runs` takes: 10 times the paper's statistics
/// (`--full`: 1000 at N = 1089), about 10⁶ runs and their files for the
/// whole set.
pub const MAX_RUNS_PER_POINT: usize = 10_000;

/// Longest cap `--condensing-cap` takes, s: a condensing gas of 11025
/// disks costs up to about 1.4 s of CPU per simulated second.
pub const MAX_CONDENSING_CAP_S: f64 = 1e5;

pub fn figures(a: &FiguresArgs) -> Result<(), Failure> {
    let budget = match (a.full, a.runs) {
        _ if a.smoke => Budget::SMOKE,
        (true, _) => Budget::FULL,
        (false, Some(k)) if !(1..=MAX_RUNS_PER_POINT).contains(&k) => {
            return Err(Failure::Input(format!(
                "runs per point (--runs) = {k} is outside the allowed range [1, {MAX_RUNS_PER_POINT}] \
                 (each point needs a run; each run is a file in DIR/runs, and the plan of all of \
                 them is held in memory)"
            )));
        }
        (false, Some(k)) => Budget::uniform(k),
        (false, None) => Budget::DEFAULT,
    };
    let budget = match a.condensing_cap {
        None => budget,
        Some(s) if (1.0..=MAX_CONDENSING_CAP_S).contains(&s) => Budget {
            condensing_cap_s: Some(s),
            ..budget
        },
        Some(s) => {
            return Err(Failure::Input(format!(
                "the condensing runs' cap (--condensing-cap) = {s} s is outside the allowed range \
                 [1, {MAX_CONDENSING_CAP_S}] s (a cap below a run's planned 50 s leaves it at 50 s; \
                 10^5 s is about a day of CPU per run)"
            )));
        }
    };
    let names: Vec<&str> = match &a.only {
        Some(n) => {
            if crate::figures::find(n).is_none() {
                return Err(Failure::Input(format!(
                    "unknown figure {n:?}; the figures are: {}",
                    crate::figures::names().join(", ")
                )));
            }
            vec![n.as_str()]
        }
        None => crate::figures::names(),
    };
    let plans: Vec<FigurePlan> = names
        .iter()
        .map(|n| plan::figure(n, budget).expect("known figure"))
        .collect();
    let units = plan::units(&plans);
    // every flag checked before anything is made
    let shard = shard(a)?;
    std::fs::create_dir_all(&a.out).map_err(|e| {
        Failure::Input(format!("cannot create the folder {}: {e}", a.out.display()))
    })?;
    crate::experiment::files::check_writable(&a.out.join("probe"))?;
    let started = Instant::now();
    if !a.merge {
        let (i, n) = shard.unwrap_or((0, 1));
        let mine = units.iter().enumerate().filter(|(k, _)| k % n == i).count();
        eprintln!(
            "{} runs in {} figure(s); this command runs shard {i}/{n}: {mine} of them, skipping those already in {}",
            units.len(),
            plans.len(),
            a.out.join("runs").display()
        );
        let ran = ensemble::run_missing(&a.out, &units, (i, n))?;
        eprintln!("ran {ran} runs in {:.1} s", started.elapsed().as_secs_f64());
        if shard.is_some() {
            eprintln!(
                "shard done; when all shards are, make the figures with `granular-gas figures --merge` and the same flags"
            );
            return Ok(());
        }
    }
    let records = ensemble::load_all(&a.out, &units)?;
    let mut by_key: HashMap<String, Vec<RunRecord>> = HashMap::new();
    for r in records {
        by_key.entry(r.key.clone()).or_default().push(r);
    }
    for p in &plans {
        output::write_figure(&a.out, p, &by_key).map_err(Failure::Input)?;
        eprintln!("wrote {}", a.out.join(format!("{}.png", p.name)).display());
    }
    eprint!("{}", unsteady_points(&plans, &by_key));
    Ok(())
}

/// The steady-state points (runs that extend until steady) some of whose
/// runs reached their cap still failing their test: no value is given for
/// them. One line each, or one line saying there are none.
fn unsteady_points(plans: &[FigurePlan], by_key: &HashMap<String, Vec<RunRecord>>) -> String {
    let mut seen = std::collections::HashSet::new();
    let mut lines = Vec::new();
    let mut steady_points = 0;
    for f in plans {
        for p in &f.points {
            let key = p.key();
            if p.params.t_max.is_none() || !seen.insert(key.clone()) {
                continue;
            }
            steady_points += 1;
            let records: Vec<&RunRecord> = by_key.get(&key).into_iter().flatten().collect();
            let st = Steadiness::of(&records);
            if !st.all_steady() {
                let cap = p.params.t_max.unwrap_or(f64::NAN);
                // a cap at the planned length: the budget does not extend it
                let how = if cap <= p.params.t_end {
                    format!("not extended past its planned {cap:.0} s in this budget")
                } else {
                    format!("{} capped at {cap:.0} s", st.capped_runs)
                };
                lines.push(format!(
                    "  {} {}: {} of {} runs steady, {how}\n",
                    f.name, p.label, st.stationary_runs, st.runs,
                ));
            }
        }
    }
    if steady_points == 0 {
        String::new()
    } else if lines.is_empty() {
        format!("every one of the {steady_points} steady-state points is steady in all its runs\n")
    } else {
        format!(
            "{} of the {steady_points} steady-state points are not steady in all their runs \
             (no value given; --condensing-cap S, --runs K or --full run them longer):\n{}",
            lines.len(),
            lines.concat()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unsteady_points_say_whether_they_were_capped_or_not_extended() {
        // fig2 in the default budget: the condensing δ = 1 points at
        // N = 11025 are not extended, the others may be
        let plans = vec![plan::figure("fig2", Budget::DEFAULT).unwrap()];
        let mut by_key: HashMap<String, Vec<RunRecord>> = HashMap::new();
        for p in &plans[0].points {
            let failing = p.label == "N=11025,delta=1,r=0.9" || p.label == "N=1089,delta=0,r=0.9";
            let record = RunRecord {
                key: p.key(),
                stationary: Some(!failing),
                capped: failing,
                ..RunRecord::default()
            };
            by_key.insert(p.key(), vec![record; p.runs]);
        }
        let text = unsteady_points(&plans, &by_key);
        assert!(
            text.starts_with("2 of the 70 steady-state points"),
            "{text}"
        );
        assert!(
            text.contains(
                "N=11025,delta=1,r=0.9: 0 of 2 runs steady, not extended past its planned 50 s"
            ),
            "{text}"
        );
        assert!(
            text.contains("N=1089,delta=0,r=0.9: 0 of 8 runs steady, 8 capped at 100 s"),
            "{text}"
        );
    }
}
