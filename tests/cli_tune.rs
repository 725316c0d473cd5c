//! `mocapsim tune` end to end: the tuned.json interface, identical answers on one thread and
//! two, the points log, `simulate --params` taking the result, and pruning (`--exhaustive`
//! gives the same answer).

mod common;
use common::*;

fn tune(dir: &std::path::Path, threads: &str, extra: &[&str]) -> serde_json::Value {
    tune_named(dir, threads, threads, "4", extra)
}

/// `tune` on 141_02 with `points` points, writing `tuned{name}.json` and `points{name}.csv`.
fn tune_named(dir: &std::path::Path, name: &str, threads: &str, points: &str, extra: &[&str]) -> serde_json::Value {
    let out = dir.join(format!("tuned{name}.json"));
    let log = dir.join(format!("points{name}.csv"));
    let mut args = vec![
        "tune",
        "fixtures/bvh/141_02.bvh",
        "--controller",
        "paper",
        "--unit-scale",
        "1",
        "--points",
        points,
        "--max-order",
        "7",
        "--seed",
        "9",
        "--threads",
        threads,
        "--out",
        out.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
    ];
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
    let o = mocapsim([
        "simulate",
        "fixtures/bvh/141_02.bvh",
        "--params",
        dir.path().join("tuned1.json").to_str().unwrap(),
        "--unit-scale",
        "1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["run"]["controller"], "paper");
    assert_eq!(v["run"]["kf"], one["kf"]);
    assert_eq!(v["mean_sq_err"], one["mean_sq_err"]);
}

#[test]
fn pruned_candidates_are_logged_with_their_bound_and_exhaustive_gives_the_same_answer() {
    let dir = tempfile::tempdir().unwrap();
    // 12 points × orders 3, 5, 7: the seed, a block of 32, then 3 more.
    let pruned = tune_named(dir.path(), "pruned", "2", "12", &[]);
    let full = tune_named(dir.path(), "full", "2", "12", &["--exhaustive"]);
    for key in ["kf", "kvc", "order", "mean_sq_err", "evaluations"] {
        assert_eq!(pruned[key], full[key], "{key}");
    }
    assert_eq!(full["pruned"], 0);
    assert_eq!((&pruned["prune"], &full["prune"]), (&serde_json::json!(true), &serde_json::json!(false)));
    let count = pruned["pruned"].as_u64().unwrap();
    assert!(count > 0, "{pruned}");
    assert_eq!(pruned["methods"][0]["pruned"], count);
    let rows = |name: &str| -> Vec<Vec<String>> {
        let text = std::fs::read_to_string(dir.path().join(format!("points{name}.csv"))).unwrap();
        assert!(text.starts_with("method,index,run,kf,kvc,order,mean_sq_err,var,status,failed_file,failed_frame,lower_bound\n"));
        text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
    };
    let (p, f) = (rows("pruned"), rows("full"));
    assert_eq!(p.iter().filter(|r| r[8] == "pruned").count() as u64, count);
    for (a, b) in p.iter().zip(&f) {
        if a[8] != "pruned" {
            assert_eq!(a, b);
            continue;
        }
        // Stopped at a frame, with no error but a lower bound below the whole run's.
        assert!(a[6].is_empty() && !a[10].is_empty(), "{a:?}");
        let bound: f64 = a[11].parse().unwrap();
        let best: f64 = pruned["mean_sq_err"].as_f64().unwrap();
        assert!(bound > best, "{a:?}");
        if b[8] == "ok" {
            assert!(bound <= b[6].parse::<f64>().unwrap() * (1.0 + 1e-9), "{a:?} against {b:?}");
        }
    }
}

#[test]
fn a_search_where_every_candidate_diverges_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let o = mocapsim([
        "tune",
        "fixtures/bvh/02_01.bvh",
        "--controller",
        "paper",
        "--kf",
        "5000",
        "--step",
        "0",
        "--points",
        "2",
        "--max-order",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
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

/// A pseudo-terminal (master, slave): the progress bar draws only on a terminal.
#[cfg(unix)]
fn pseudo_terminal() -> (std::fs::File, std::fs::File) {
    use std::os::fd::FromRawFd;
    let (mut master, mut slave) = (-1, -1);
    // Wide enough that the bar's line keeps its "N/M sims" count.
    let size = libc::winsize { ws_row: 24, ws_col: 160, ws_xpixel: 0, ws_ypixel: 0 };
    // SAFETY: openpty writes two descriptors into the two ints; the name and termios pointers
    // may be null, and the window size outlives the call.
    let rc = unsafe { libc::openpty(&mut master, &mut slave, std::ptr::null_mut(), std::ptr::null(), &size) };
    assert_eq!(rc, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both descriptors are open and owned by nothing else.
    unsafe { (std::fs::File::from_raw_fd(master), std::fs::File::from_raw_fd(slave)) }
}

/// The largest simulation count the progress bar has shown (`… 3/900 sims …`).
fn simulations_shown(progress: &str) -> usize {
    progress
        .match_indices(" sims")
        .filter_map(|(at, _)| {
            let count = progress[..at].rsplit(|c: char| c.is_whitespace() || c == ']').next()?;
            count.split('/').next()?.parse().ok()
        })
        .max()
        .unwrap_or(0)
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_cleanly_and_still_writes_the_best_so_far() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    use std::sync::mpsc::{self, RecvTimeoutError};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let (mut terminal, stderr_side) = pseudo_terminal();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mocapsim"))
        .args([
            "tune",
            "fixtures/bvh/12_01.bvh",
            "--controller",
            "paper",
            "--unit-scale",
            "1",
            "--points",
            "100000",
            "--max-order",
            "19",
            "--threads",
            "1",
            "--out",
        ])
        .arg(&out)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::from(stderr_side))
        .spawn()
        .unwrap();
    // Read the terminal as the tuner draws on it (a full pty would block the tuner).
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        // Ends with an error (EIO) or 0 once the tuner has exited and closed its side.
        while let Ok(n @ 1..) = terminal.read(&mut buf) {
            if tx.send(buf[..n].to_vec()).is_err() {
                break;
            }
        }
    });
    // Interrupt, as a terminal's Ctrl-C would, once the bar counts a finished simulation; the
    // deadline only keeps a broken tuner from hanging the suite (a simulation takes about a second).
    let deadline = Instant::now() + Duration::from_secs(120);
    let mut progress = String::new();
    while simulations_shown(&progress) == 0 {
        assert!(Instant::now() < deadline, "no progress within 120 s; the tuner drew:\n{progress}");
        match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(bytes) => progress.push_str(&String::from_utf8_lossy(&bytes)),
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                panic!("the tuner closed its terminal before any progress:\n{progress}")
            }
        }
    }
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: kill only sends a signal; the child has not been waited for, so its pid is ours.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0, "{}", std::io::Error::last_os_error());
    let started = Instant::now();
    let code = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s.code();
        }
        assert!(started.elapsed() < Duration::from_secs(60), "tune did not stop after Ctrl-C");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert_eq!(code, Some(130));
    let v = json(&out);
    assert_eq!(v["stopped"], true);
    assert!(v["evaluations"].as_u64().unwrap() >= 1 && v["evaluations"].as_u64().unwrap() < 100000 * 9);
    assert!(v["mean_sq_err"].as_f64().unwrap().is_finite());
}

#[test]
fn simulations_shown_reads_the_bars_count() {
    assert_eq!(simulations_shown(""), 0);
    assert_eq!(simulations_shown("monte-carlo [>    ] 0/900000 sims, 0/s"), 0);
    let drawn = "\r\x1b[2Kmonte-carlo [>    ] 0/900000 sims, 0/s\r\x1b[2Kmonte-carlo [=>   ] 12/900000 sims, 3.1/s";
    assert_eq!(simulations_shown(drawn), 12);
}
