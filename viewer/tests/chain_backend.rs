//! The test double itself gives consistent data (so the demo and tests rely on something sane).

mod support;

use mocapsim_viewer::backend::Backend;
use support::chain_backend::{ChainBackend, DIVERGE_KF, default_settings};

#[test]
fn chain_playback_is_valid_and_settings_matter() {
    let backend = ChainBackend::default();
    let s = default_settings();
    let p = backend.simulate(&s, &|_| {}).expect("simulate");
    assert_eq!(p.validate(), Ok(()));
    assert_eq!(p.diverged_at, None);
    let mut stiff = s.clone();
    stiff.kf = s.kf.map(|kf| kf * 4.0);
    let q = backend.simulate(&stiff, &|_| {}).expect("simulate");
    let err = |p: &mocapsim_viewer::Playback| (0..p.num_frames()).filter_map(|i| p.mean_sq_error(i)).sum::<f32>();
    assert!(err(&q) < err(&p), "higher kf should track better");
    stiff.kf = Some(DIVERGE_KF * 2.0);
    assert!(backend.simulate(&stiff, &|_| {}).expect("simulate").diverged_at.is_some());
}

#[test]
fn locked_and_uncontrolled_joints_change_the_run() {
    let backend = ChainBackend::default();
    let s = default_settings();
    let p = backend.simulate(&s, &|_| {}).expect("simulate");
    let mut locked = s.clone();
    mocapsim_viewer::settings::set_locked(&mut locked, "link2", true);
    let q = backend.simulate(&locked, &|_| {}).expect("simulate");
    assert_ne!(p.bodies, q.bodies);
}

#[test]
fn scenario_round_trip() {
    let backend = ChainBackend::default();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("s.toml");
    let mut s = default_settings();
    s.kf = Some(3.5);
    s.order = Some(7);
    mocapsim_viewer::settings::set_mass(&mut s, "link1", 2.5, true);
    backend.save_scenario(&s, &path).expect("save");
    assert_eq!(backend.load_scenario(&path).expect("load"), s);
    std::fs::write(&path, "kff = 4\n").expect("write");
    let err = backend.load_scenario(&path).expect_err("unknown key accepted");
    assert!(err.contains("kff"), "{err}");
}
