//! `mocapsim tune` end to end: the tuned.json interface, identical answers on one thread and
//! two, the points log, and `simulate --params` taking the result.

mod common;
use common::*;

fn tune(dir: &std::path::Path, threads: &str, extra: &[&str]) -> serde_json::Value {
    let out = dir.join(format!("tuned{threads}.json"));
    let log = dir.join(format!("points{threads}.csv"));
    let mut args = vec!["tune", "fixtures/bvh/141_02.bvh", "--controller", "paper", "--unit-scale", "1", "--points", "4", "--max-order", "7", "--seed", "9", "--threads", threads, "--out", out.to_str().unwrap(), "--log", log.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = mocapsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    json(&out)
}

#[test]
fn tuned_json_is_the_same_on_one_thread_and_two_and_simulate_uses_it() {
    let dir = tempfile::tempdir().unwrap();
    let one = tune(dir.path(), "1", &[]);
    let two = tune(dir.path(), "2", &[]);
    for key in ["kf", "kvc", "order", "mean_sq_err", "evaluations"] {
        assert!(one.get(key).is_some(), "missing {key}");
        assert_eq!(one[key], two[key], "{key}");
    }
    assert_eq!(one["evaluations"], 4 * 3);
    let log = std::fs::read_to_string(dir.path().join("points1.csv")).unwrap();
    assert!(log.starts_with("method,index,run,kf,kvc,order,mean_sq_err,var,status"));
    assert_eq!(log.lines().count(), 1 + 12);
    // simulate --params reproduces the tuned error.
    let o = mocapsim(["simulate", "fixtures/bvh/141_02.bvh", "--params", dir.path().join("tuned1.json").to_str().unwrap(), "--unit-scale", "1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["run"]["controller"], "paper");
    assert_eq!(v["run"]["kf"], one["kf"]);
    assert_eq!(v["mean_sq_err"], one["mean_sq_err"]);
}

#[test]
fn a_search_where_every_candidate_diverges_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let o = mocapsim(["tune", "fixtures/bvh/02_01.bvh", "--controller", "paper", "--kf", "5000", "--step", "0", "--points", "2", "--max-order", "3", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("every one of the 2 candidates diverged"), "{}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn both_methods_plot_their_convergence() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("c.png");
    let v = tune(dir.path(), "2", &["--method", "both", "--plot", plot.to_str().unwrap()]);
    assert_eq!(v["methods"].as_array().unwrap().len(), 2);
    assert!(std::fs::read(&plot).unwrap().starts_with(b"\x89PNG"));
}
