//! Headless rendering: bodies, ghost, grid, highlight, depth order and force arrows show up in
//! the image.
//!
//! Needs a graphics adapter (a GPU, or Mesa's lavapipe: `apt-get install mesa-vulkan-drivers`).
//! Without any adapter at all each test prints why and passes, unless
//! `MOCAPSIM_REQUIRE_GPU_ADAPTER=1` is set (as CI does), when it fails.

mod support;

use glam::Vec3;
use image::RgbaImage;
use mocapsim_viewer::camera::OrbitCamera;
use mocapsim_viewer::playback::PlacedShape;
use mocapsim_viewer::render::{Headless, RenderError, SceneFrame, render_stills, render_stills_on};
use support::chain_backend::{ChainBackend, default_settings};

const SIZE: (u32, u32) = (320, 240);

/// Prints why a test is skipped when no adapter at all exists; fails instead when
/// `MOCAPSIM_REQUIRE_GPU_ADAPTER=1` says one must.
fn skip_for_no_adapter(why: &str) {
    if std::env::var("MOCAPSIM_REQUIRE_GPU_ADAPTER").is_ok_and(|v| v == "1") {
        panic!("MOCAPSIM_REQUIRE_GPU_ADAPTER=1 but there is no graphics adapter ({why})");
    }
    println!("SKIPPED: no graphics adapter ({why}); install mesa-vulkan-drivers to run this test");
}

/// Renders, or returns `None` when no adapter at all exists (see [`skip_for_no_adapter`]).
fn stills(frames: &[SceneFrame], size: (u32, u32)) -> Option<RgbaImage> {
    match Headless::open() {
        Ok(gpu) => {
            println!("rendering on {}", gpu.adapter_name);
            Some(render_stills_on(&gpu, frames, size).unwrap_or_else(|e| panic!("render failed: {e}")))
        }
        Err(RenderError::NoAdapter(why)) => {
            skip_for_no_adapter(&why);
            None
        }
        Err(e) => panic!("could not open a device: {e}"),
    }
}

#[test]
fn render_stills_opens_its_own_device() {
    match render_stills(&[synthetic(0.0)], (64, 48)) {
        Ok(img) => assert_eq!(img.dimensions(), (64, 48)),
        Err(RenderError::NoAdapter(why)) => skip_for_no_adapter(&why),
        Err(e) => panic!("render failed: {e}"),
    }
}

fn is_ghost(p: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    b > r + 60 && b > g + 20
}

fn is_body(p: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    r > g + 40 && g > b && r > b + 70
}

fn is_highlight(p: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    r > 150 && g > 110 && b < 60 && (r - g) < 45
}

fn is_ground_arrow(p: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    g > r + 60 && g > b + 60
}

fn count(img: &RgbaImage, f: fn(&image::Rgba<u8>) -> bool) -> usize {
    img.pixels().filter(|p| f(p)).count()
}

fn distinct_colours(img: &RgbaImage) -> usize {
    let mut set: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    set.sort_unstable();
    set.dedup();
    set.len()
}

/// Three bodies and a four-joint ghost standing beside them.
fn synthetic(offset: f32) -> SceneFrame {
    let ghost: Vec<Vec3> = (0..4).map(|i| Vec3::new(0.6, 0.3 + 0.4 * i as f32, 0.0)).collect();
    SceneFrame {
        camera: OrbitCamera::default(),
        bodies: vec![
            PlacedShape::Capsule { a: Vec3::new(offset, 0.2, 0.0), b: Vec3::new(offset, 1.0, 0.0), radius: 0.12 },
            PlacedShape::Capsule { a: Vec3::new(offset, 1.0, 0.0), b: Vec3::new(offset + 0.3, 1.5, 0.0), radius: 0.1 },
            PlacedShape::Sphere { center: Vec3::new(offset + 0.3, 1.7, 0.0), radius: 0.15 },
        ],
        body_joint: vec![1, 2, 3],
        ghost_joints: ghost,
        bones: vec![(0, 1), (1, 2), (2, 3)],
        floor_height: Some(0.0),
        highlight_joint: None,
        arrows: vec![],
    }
    .framed(SIZE.0 as f32 / SIZE.1 as f32)
}

#[test]
fn scene_shows_bodies_and_ghost() {
    let Some(img) = stills(&[synthetic(0.0)], SIZE) else {
        return;
    };
    assert_eq!(img.dimensions(), SIZE);
    assert!(distinct_colours(&img) > 50, "image looks blank: {} colours", distinct_colours(&img));
    assert!(count(&img, is_body) > 200, "too few body pixels: {}", count(&img, is_body));
    assert!(count(&img, is_ghost) > 100, "too few ghost pixels: {}", count(&img, is_ghost));
    assert_eq!(count(&img, is_highlight), 0);
}

#[test]
fn force_arrows_are_drawn_only_when_the_frame_has_them() {
    use mocapsim_viewer::forces::{Arrow, ForceKind};
    let plain = synthetic(0.0);
    let mut with = plain.clone();
    with.arrows = vec![Arrow { kind: ForceKind::Ground, tail: Vec3::new(-0.5, 0.0, 0.0), tip: Vec3::new(-0.5, 0.9, 0.0) }];
    let Some(img) = stills(&[plain, with], SIZE) else { return };
    let (w, h) = SIZE;
    let green = |x0: u32| (0..h).flat_map(|y| (x0..x0 + w).map(move |x| (x, y))).filter(|&(x, y)| is_ground_arrow(img.get_pixel(x, y))).count();
    assert_eq!(green(0), 0, "no arrow, no green");
    assert!(green(w) > 100, "too few arrow pixels: {}", green(w));
}

#[test]
fn different_scenes_give_different_images() {
    let Some(img) = stills(&[synthetic(0.0), synthetic(-0.4)], SIZE) else {
        return;
    };
    assert_eq!(img.dimensions(), (SIZE.0 * 2, SIZE.1), "two panels side by side");
    let (w, h) = SIZE;
    let differing = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| img.get_pixel(x, y) != img.get_pixel(x + w, y)).count();
    assert!(differing > 500, "panels nearly identical: {differing} pixels differ");
}

#[test]
fn highlighted_joint_bodies_change_colour() {
    let mut frame = synthetic(0.0);
    frame.highlight_joint = Some(3);
    let Some(img) = stills(&[frame], SIZE) else { return };
    assert!(count(&img, is_highlight) > 100, "no highlight pixels: {}", count(&img, is_highlight));
    assert!(count(&img, is_body) > 100, "other bodies keep their colour");
}

#[test]
fn nearer_body_hides_farther_one_whatever_the_order() {
    // A highlighted sphere behind a plain one, straight along the view axis.
    let camera = OrbitCamera { target: Vec3::ZERO, yaw: 0.0, pitch: 0.0, distance: 4.0, fov_y: 0.8 };
    let near = PlacedShape::Sphere { center: Vec3::new(0.0, 0.0, 1.0), radius: 0.3 };
    let far = PlacedShape::Sphere { center: Vec3::new(0.0, 0.0, -1.0), radius: 1.0 };
    let make = |bodies: Vec<PlacedShape>, body_joint: Vec<usize>| SceneFrame {
        camera,
        bodies,
        body_joint,
        ghost_joints: vec![],
        bones: vec![],
        floor_height: None,
        highlight_joint: Some(7),
        arrows: vec![],
    };
    let frames = [make(vec![near, far], vec![0, 7]), make(vec![far, near], vec![7, 0])];
    let Some(img) = stills(&frames, SIZE) else { return };
    let (w, h) = SIZE;
    for panel in 0..2 {
        let centre = img.get_pixel(panel * w + w / 2, h / 2);
        assert!(is_body(centre), "panel {panel}: centre {centre:?} should be the near body");
        // Around the near sphere, the far highlighted one still shows.
        let side = img.get_pixel(panel * w + w / 2 + w / 7, h / 2);
        assert!(is_highlight(side), "panel {panel}: side {side:?} should be the far body");
    }
}

#[test]
fn ground_grid_is_drawn_only_with_a_floor() {
    let with = synthetic(0.0);
    let without = SceneFrame { floor_height: None, ..with.clone() };
    let Some(img) = stills(&[with, without], SIZE) else {
        return;
    };
    let (w, h) = SIZE;
    // Bottom rows are floor (camera looks slightly down at a scene standing on it).
    let differing = (h - 40..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| img.get_pixel(x, y) != img.get_pixel(x + w, y)).count();
    assert!(differing > 1000, "grid not visible: {differing} pixels differ");
}

#[test]
fn chain_playback_renders_and_saves_a_png() {
    let playback = ChainBackend::default().run(&default_settings(), &|_| {});
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let frames: Vec<SceneFrame> = [0, 40].iter().map(|&i| SceneFrame::from_playback(&playback, i, OrbitCamera::default()).framed(aspect)).collect();
    let Some(img) = stills(&frames, SIZE) else { return };
    assert!(count(&img, is_body) > 100);
    assert!(count(&img, is_ghost) > 50);
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("chain.png");
    mocapsim_viewer::render::save_png(&img, &path, &[]).expect("save");
    if let Ok(keep) = std::env::var("MOCAPSIM_KEEP_STILL") {
        let _ = std::fs::copy(&path, keep);
    }
    let back = image::open(&path).expect("open").to_rgba8();
    assert_eq!(back, img);
}

#[test]
fn ghost_inside_a_body_still_shows_through() {
    let camera = OrbitCamera { target: Vec3::ZERO, yaw: 0.0, pitch: 0.0, distance: 2.0, fov_y: 0.8 };
    let with_ghost = SceneFrame {
        camera,
        bodies: vec![PlacedShape::Sphere { center: Vec3::ZERO, radius: 0.5 }],
        body_joint: vec![0],
        ghost_joints: vec![Vec3::new(0.0, -0.4, 0.0), Vec3::new(0.0, 0.4, 0.0)],
        bones: vec![(0, 1)],
        floor_height: None,
        highlight_joint: None,
        arrows: vec![],
    };
    let without = SceneFrame { ghost_joints: vec![], bones: vec![], ..with_ghost.clone() };
    let Some(img) = stills(&[with_ghost, without], SIZE) else {
        return;
    };
    let (w, h) = SIZE;
    let blueness = |p: &image::Rgba<u8>| i32::from(p.0[2]) - i32::from(p.0[0]);
    let inside = img.get_pixel(w / 2, h / 2);
    let plain = img.get_pixel(w + w / 2, h / 2);
    assert!(blueness(inside) > blueness(plain) + 30, "hidden ghost not visible: {inside:?} vs {plain:?}");
}

#[test]
fn impossible_sizes_are_errors_not_panics() {
    let Some(_) = stills(&[synthetic(0.0)], (8, 8)) else {
        return;
    };
    match render_stills(&[synthetic(0.0)], (1_000_000, 10)) {
        Err(RenderError::InvalidRequest(msg)) => assert!(msg.contains("limit"), "{msg}"),
        other => panic!("expected InvalidRequest, got {other:?}"),
    }
    assert!(matches!(render_stills(&[synthetic(0.0)], (0, 10)), Err(RenderError::InvalidRequest(_))));
}
