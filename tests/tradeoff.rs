//! `granular-gas tradeoff --quick`: the files it writes, the failures it
//! reports, and its numbers against theory computed here.

mod common;

use std::path::PathBuf;
use std::process::Command;

use granular_gas::physics::Params;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granular-gas-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Splits one CSV line, honouring quoted fields.
fn split_csv(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                out.last_mut().unwrap().push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(String::new()),
            c => out.last_mut().unwrap().push(c),
        }
    }
    out
}

#[test]
fn quick_tradeoff_writes_the_chart_and_a_row_per_setting() {
    let dir = scratch("tradeoff");
    let o = Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(["tradeoff", "--quick", "--scene", "homogeneous", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("tradeoff.csv")).unwrap();
    let mut lines = csv.lines();
    let header = split_csv(lines.next().unwrap());
    let required = [
        "scene",
        "method",
        "setting",
        "cost_s_per_sim_s",
        "cost_s_per_sample",
        "error_t_eq",
        "error_shape",
    ];
    assert_eq!(&header[..7], &required);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<Vec<String>> = lines.map(split_csv).collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    for method in ["mean-field", "event-driven", "soft-disk"] {
        assert!(rows.iter().any(|r| r[col("method")] == method), "{method}");
    }
    // a soft-disk step of a whole contact duration is caught and reported
    let coarse: Vec<_> = rows
        .iter()
        .filter(|r| r[col("setting")].contains(" 1 steps/contact"))
        .collect();
    assert_eq!(coarse.len(), 3);
    for r in coarse {
        assert!(r[col("status")].starts_with("soft disks:"), "{:?}", r);
        assert_eq!(r[col("error_t_eq")], "nan");
    }
    // finished runs have a positive cost and a finite error
    for r in rows
        .iter()
        .filter(|r| r[col("status")] == "ok" && r[1] != "mean-field")
    {
        let cost: f64 = r[col("cost_s_per_sim_s")].parse().unwrap();
        let err: f64 = r[col("error_t_eq")].parse().unwrap();
        assert!(cost > 0.0 && err.is_finite(), "{r:?}");
    }
    // the reference against theory: T_ref / T_mf within 10% at r = 0.9,
    // delta = 0 (Fig. 2), and the mean-field row's error is |T_mf/T_ref - 1|
    // with T_mf computed here from Eq. (4)
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let t_ref = json[0]["reference"]["t_eq"].as_f64().unwrap();
    let p = Params {
        n: 256,
        ..granular_gas::experiment::tradeoff::Scenario::Homogeneous.params()
    };
    let t_mf = common::t_mf(&p);
    assert!(
        (t_ref / t_mf - 1.0).abs() < 0.1,
        "T_ref {t_ref}, T_mf {t_mf}"
    );
    let mf = rows.iter().find(|r| r[1] == "mean-field").unwrap();
    let err: f64 = mf[col("error_t_eq")].parse().unwrap();
    assert!((err - (t_mf / t_ref - 1.0).abs()).abs() < 1e-6);
    // the event-driven gas is near-Maxwellian here: kurtosis 3 within 5%
    let k_ref = json[0]["reference"]["kurtosis"].as_f64().unwrap();
    assert!((k_ref / 3.0 - 1.0).abs() < 0.05, "kurtosis {k_ref}");
    let png = image::open(dir.join("tradeoff.png")).unwrap();
    assert_eq!((png.width(), png.height()), (1800, 660));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unknown_scene_is_refused_before_anything_runs() {
    let dir = scratch("tradeoff-bad");
    let o = Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(["tradeoff", "--scene", "nope", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nope") && err.contains("homogeneous, multiplicative"),
        "{err}"
    );
    assert!(!dir.join("tradeoff.csv").exists());
}
