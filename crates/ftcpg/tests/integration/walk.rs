//! `ftcpg walk`: the healthy open-loop trot covers ground; bad input is one clear line. And
//! `ftcpg replay`: a playground scenario (file or link) replays to its pinned digest.

use std::path::Path;
use std::process::Command;

use ftcpg::walk::{WalkSpec, run_walk};
use ftcpg_cpg::{CpgParams, Modulation};
use ftcpg_sim::{SimConfig, TerrainKind};

fn default_walk(seconds: f64) -> WalkSpec {
    WalkSpec {
        cpg: CpgParams::default(),
        modulation: Modulation::uniform(1.85, 1.5, 2.0),
        sim: SimConfig::default(),
        seconds,
        seed: 0,
        faults: Vec::new(),
    }
}

#[test]
fn the_default_trot_walks_a_metre_in_ten_seconds_without_falling() {
    let report = run_walk(&default_walk(10.0), None).unwrap();
    assert!(
        report.distance_m >= 1.0,
        "walked only {} m",
        report.distance_m
    );
    assert!(!report.fell);
    assert!(report.min_base_height_m > 0.15);
    assert_eq!(report.sim_seconds, 10.0);
}

#[test]
fn the_default_trot_also_walks_on_rough_terrain() {
    let spec = WalkSpec {
        sim: SimConfig {
            terrain: TerrainKind::PAPER_ROUGH,
            ..SimConfig::default()
        },
        ..default_walk(10.0)
    };
    let report = run_walk(&spec, None).unwrap();
    assert!(report.distance_m >= 1.0 && !report.fell, "{report:?}");
}

fn ftcpg(args: &[&str]) -> (i32, String, String) {
    ftcpg_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

fn ftcpg_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ftcpg"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn json_has_the_documented_fields() {
    let (code, out, err) = ftcpg(&[
        "walk",
        "--seconds",
        "1",
        "--json",
        "--fault",
        "FL_calf=lock@0.5",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    for key in [
        "distance_m",
        "mean_vx",
        "min_base_height_m",
        "fell",
        "sim_seconds",
        "wall_seconds",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {out}");
    }
    assert_eq!(v["sim_seconds"], 1.0);
    assert_eq!(v["faults"][0], "FL_calf=lock@0.5");
}

#[test]
fn csv_has_one_row_per_step_and_a_column_per_signal() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("ftcpg-walk.csv");
    let (code, _, err) = ftcpg(&[
        "walk",
        "--seconds",
        "0.5",
        "--csv",
        path.to_str().unwrap(),
        "--fault",
        "HR=222@0.2",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 100);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(header.len(), 14 + 4 * 12 + 4 + 24);
    assert!(
        header.contains(&"q_FL_calf")
            && header.contains(&"theta_HR")
            && header.contains(&"contact_FL")
    );
    let last: Vec<&str> = lines[100].split(',').collect();
    assert_eq!(last.len(), header.len());
    let health = header.iter().position(|h| *h == "health_HR_calf").unwrap();
    assert_eq!(last[health], "2");
}

#[test]
fn bad_input_is_one_line_naming_the_bad_value() {
    for (args, needle) in [
        (vec!["walk", "--fault", "FL_knee=lock"], "FL_knee"),
        (vec!["walk", "--fault", "FL_calf=melt"], "melt"),
        (vec!["walk", "--fault", "FL_calf=lock@later"], "later"),
        (vec!["walk", "--gait", "gallop"], "gallop"),
        (vec!["walk", "--terrain", "ice"], "ice"),
        (vec!["walk", "--mu-x", "7"], "7"),
        (vec!["walk", "--freq", "-1"], "-1"),
        (vec!["walk", "--seconds", "0"], "0"),
        (vec!["walk", "--body-height", "2"], "2"),
        (vec!["walk", "--solver-iterations", "0"], "0"),
    ] {
        let (code, out, err) = ftcpg(&args);
        assert_ne!(code, 0, "{args:?} should fail");
        assert!(out.is_empty(), "{args:?} printed {out}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: {err}");
        assert!(
            lines[0].contains(needle) && lines[0].starts_with("error:"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"));
    }
}

/// `ftcpg replay` from the workspace root, where `models/` is.
fn ftcpg_replay(args: &[&str]) -> (i32, String, String) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let args: Vec<&str> = std::iter::once("replay")
        .chain(args.iter().copied())
        .collect();
    ftcpg_in(&root, &args)
}

#[test]
fn replay_gives_the_pinned_scenario_its_digest_from_a_file_and_from_a_link() {
    use ftcpg_scenario::reference::{SUDDEN_FAULT_DIGEST, SUDDEN_FAULT_SCENARIO};
    let digest = format!("{SUDDEN_FAULT_DIGEST:#018x}");
    let (code, out, err) = ftcpg_replay(&["tests/scenarios/sudden_fault_FL.json", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["digest"], digest.as_str());
    assert_eq!(v["steps"], 1600);
    assert!(
        (v["sim_seconds"].as_f64().unwrap() - 8.0).abs() < 1e-6,
        "{v}"
    );
    assert!(
        v["fell"].is_boolean() && v["distance_m"].as_f64().unwrap() > 0.5,
        "{v}"
    );

    let scenario = ftcpg_scenario::Scenario::from_json(SUDDEN_FAULT_SCENARIO).unwrap();
    let link = ftcpg_scenario::link::link("http://localhost:8080/", &scenario);
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let (code, out, err) = ftcpg_replay(&[&link, "--csv", csv.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(&digest) && out.contains("1600 steps"), "{out}");
    let csv = std::fs::read_to_string(csv).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("t,x,y,z,qx"));
    assert_eq!(lines.count(), 1600, "one row per physics step");
}

#[test]
fn replay_of_a_bad_link_or_a_missing_model_is_one_clear_line() {
    let (code, _, err) = ftcpg_replay(&["http://localhost:8080/#scenario=AAAA"]);
    assert_ne!(code, 0);
    assert!(err.contains("cut short or corrupt"), "{err}");
    let (code, _, err) = ftcpg_replay(&[
        "tests/scenarios/sudden_fault_FL.json",
        "--models",
        "/nonexistent",
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("bundled:healthy") && err.contains("/nonexistent"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
