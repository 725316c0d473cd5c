//! Frame-by-frame worst link gap and joint error of the constrained skeleton (diagnostics).
use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{JointFrame, PreparedCapture, SimConfig, Simulation};

fn main() {
    let file = std::env::args().nth(1).expect("file");
    let threshold: f64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(0.5);
    let capture = PreparedCapture::new(&Capture::load(&file, CaptureOptions::default()).unwrap());
    let controller = match std::env::var("CONTROLLER").as_deref() {
        Ok("torque") => mocapsim_sim::ControllerKind::Torque,
        Ok("paper") => mocapsim_sim::ControllerKind::Paper,
        _ => mocapsim_sim::ControllerKind::Pd,
    };
    let config = SimConfig { ground: std::env::args().nth(3).is_none(), controller, ..SimConfig::default() };
    let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: Some(capture.rotations(k)), velocities: None };
    let mut sim = Simulation::new(&capture, &config, frame(0)).unwrap();
    let mm = sim.setup().metres_per_unit * 1000.0;
    for k in 1..capture.frame_count() {
        sim.step(frame(k)).unwrap();
        let gaps = sim.link_gaps();
        let (l, g) = gaps.iter().enumerate().fold((0, 0.0), |a, (l, &g)| if g > a.1 { (l, g) } else { a });
        if g * mm > threshold {
            let link = sim.plan().links[l];
            let (j, e) = sim.sq_errors().iter().enumerate().fold((0, 0.0), |a, (j, &e)| if e > a.1 { (j, e) } else { a });
            println!(
                "frame {} gap {:.2} mm at {} (child {}) | worst err {} {:.2} mm",
                sim.frame(),
                g * mm,
                capture.names[link.joint],
                capture.names[sim.plan().bodies[link.child].joint],
                capture.names[j],
                e.sqrt() * mm
            );
        }
    }
}
