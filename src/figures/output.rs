//! Writes a figure: `DIR/NAME.csv` (data with errors), `DIR/NAME.json`
//! (parameters and fitted values) and `DIR/NAME.png` (the chart), from the
//! finished runs of its points.

use std::collections::HashMap;
use std::path::Path;

use serde_json::json;

use super::Reduced;
use super::ensemble::RunRecord;
use super::plan::FigurePlan;
use super::plot::draw;
use crate::experiment::files;

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    files::write_atomically(path, |w| w.write_all(text.as_bytes())).map_err(|e| e.to_string())
}

/// The figure of `plan` reduced from `records` (by key): its table, JSON
/// and panels.
pub fn reduce_figure(
    plan: &FigurePlan,
    records: &HashMap<String, Vec<RunRecord>>,
) -> Result<(Reduced, usize), String> {
    let figure = super::find(plan.name).ok_or_else(|| format!("unknown figure {}", plan.name))?;
    let runs: Vec<_> = plan
        .points
        .iter()
        .map(|p| {
            let recs: Vec<&RunRecord> = records
                .get(&p.key())
                .map(|v| v.iter().collect())
                .unwrap_or_default();
            (p, recs)
        })
        .collect();
    let total = runs.iter().map(|(_, r)| r.len()).sum::<usize>();
    Ok((figure.reduce(&runs)?, total))
}

/// Writes `DIR/NAME.{csv,json,png}` for `plan` from `records` (by key), and
/// returns the JSON.
pub fn write_figure(
    dir: &Path,
    plan: &FigurePlan,
    records: &HashMap<String, Vec<RunRecord>>,
) -> Result<serde_json::Value, String> {
    let (reduced, total) = reduce_figure(plan, records)?;
    let name = plan.name;
    write_text(&dir.join(format!("{name}.csv")), &reduced.csv)?;
    let mut json = reduced.json;
    json["runs_total"] = total.into();
    json["parameters"] = plan
        .points
        .iter()
        .map(|p| json!({"label": p.label, "params": p.params}))
        .collect::<Vec<_>>()
        .into();
    write_text(
        &dir.join(format!("{name}.json")),
        &serde_json::to_string_pretty(&json).expect("json"),
    )?;
    draw(&dir.join(format!("{name}.png")), &reduced.panels)?;
    Ok(json)
}

/// A value for a figure's JSON: `None` (written `null`) where it is not
/// finite (no value, as for a point whose runs are not all steady).
pub fn number(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}
