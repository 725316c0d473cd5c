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
    stiff.kf *= 4.0;
    let q = backend.simulate(&stiff, &|_| {}).expect("simulate");
    let err = |p: &mocapsim_viewer::Playback| {
        (0..p.num_frames())
            .filter_map(|i| p.mean_sq_error(i))
            .sum::<f32>()
    };
    assert!(err(&q) < err(&p), "higher kf should track better");
    stiff.kf = DIVERGE_KF * 2.0;
    assert!(
        backend
            .simulate(&stiff, &|_| {})
            .expect("simulate")
            .diverged_at
            .is_some()
    );
}

#[test]
fn scenario_round_trip() {
    let backend = ChainBackend::default();
    let dir = std::env::temp_dir().join(format!("mocapsim-viewer-scn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("s.toml");
    let mut s = default_settings();
    s.kf = 3.5;
    s.order = 7;
    backend.save_scenario(&s, &path).expect("save");
    assert_eq!(backend.load_scenario(&path).expect("load"), s);
    std::fs::write(&path, "order = 4\n").expect("write");
    assert!(backend.load_scenario(&path).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
