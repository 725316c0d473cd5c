//! A simulator run turned into the viewer's [`Playback`]: ghost, bodies and errors per frame,
//! in the Y-up metre render space.

use glam::{DVec3, Vec3};
use mocapsim_sim::{BodyPose, ControllerKind, PreparedCapture, RunOutput};

use super::space::RenderSpace;
use crate::forces::{FrameForces, RunForces, feet_anchor};
use crate::playback::{PlacedShape, Playback};

/// Builds the playback of `out`, a run of `prepared` recorded with `trace` and `poses`.
pub fn playback_from_run(prepared: &PreparedCapture, out: &RunOutput, space: &RenderSpace) -> Result<Playback, String> {
    let frames = out.frames.len();
    let first_frame = *out.frames.first().ok_or("the run recorded no frames")?;
    if out.poses.len() != frames || out.positions.len() != frames {
        return Err(format!(
            "the run recorded {} poses and {} position rows for {frames} frames; it must be run with poses recorded",
            out.poses.len(),
            out.positions.len()
        ));
    }
    if out.trace.len() + 1 != frames {
        return Err(format!("the run recorded {} error rows for {frames} frames; it must be run with the trace recorded", out.trace.len()));
    }
    if let Some((i, &f)) = out.frames.iter().enumerate().find(|&(i, &f)| f != first_frame + i) {
        return Err(format!("recorded frame {i} is file frame {f}, expected {}", first_frame + i));
    }
    let mocap = |f: usize| -> Result<&[DVec3], String> {
        f.checked_sub(prepared.first_frame)
            .filter(|&k| k < prepared.frame_count())
            .map(|k| prepared.positions(k))
            .ok_or_else(|| format!("the run has frame {f}, which the capture does not"))
    };
    let ghost = out.frames.iter().map(|&f| Ok(mocap(f)?.iter().map(|&p| space.point(p)).collect())).collect::<Result<Vec<Vec<_>>, String>>()?;
    // The trace starts at the second frame; the first is the initial pose, measured here the
    // same way (squared distance of each simulated reference point from its joint).
    let start_error = mocap(first_frame)?.iter().zip(&out.positions[0]).map(|(m, s)| m.distance_squared(*s) as f32).collect();
    let sq_error = std::iter::once(start_error).chain(out.trace.iter().cloned()).collect();
    // A compound body is drawn (and picked) bone by bone: each shape names its bone's joint.
    let bodies = out.poses.iter().map(|row| row.iter().flat_map(|pose| body_shapes(pose, space)).map(|(_, s)| s).collect()).collect();
    let body_joint = out.poses[0].iter().flat_map(|pose| body_shapes(pose, space)).map(|(j, _)| j).collect();
    let bones = prepared.parent.iter().enumerate().filter_map(|(child, parent)| parent.map(|p| (p, child))).collect();
    let forces = run_forces(prepared, out, space, &ghost)?;
    let joint_masses = out.joint_masses.clone();
    let playback = Playback {
        frame_time: prepared.frame_time,
        first_frame,
        joint_names: prepared.names.clone(),
        bones,
        ghost,
        bodies,
        body_joint,
        sq_error,
        diverged_at: out.metrics.diverged.then_some(frames - 1),
        floor_height: out.info.ground_plane.map(|g| space.height(g)),
        forces,
        joint_masses,
        root_joint: prepared.find(&out.info.root_joint).unwrap_or(0),
    };
    playback.validate()?;
    Ok(playback)
}

/// The residual and ground forces of `out` per frame, in render axes (`ghost` is the capture in
/// render space, for the figure's height); `None` when the run's weight M·g is not positive.
pub fn run_forces(prepared: &PreparedCapture, out: &RunOutput, space: &RenderSpace, ghost: &[Vec<Vec3>]) -> Result<Option<RunForces>, String> {
    if out.physics.len() != out.trace.len() {
        return Err(format!(
            "the run recorded {} force rows for {} error rows; it must be run with the trace recorded",
            out.physics.len(),
            out.trace.len()
        ));
    }
    let weight = (out.info.body_mass * out.info.gravity) as f32;
    if !(weight.is_finite() && weight > 0.0) {
        return Ok(None);
    }
    let first = ghost.first().map_or(&[][..], Vec::as_slice);
    let figure_height = first.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max) - first.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    // The figure's root (a ground-level mover root stands apart from it).
    let root = prepared.find(&out.info.root_joint).unwrap_or(0);
    let floor = out.info.floor.map(|f| space.height(f));
    // `physics` starts at the second frame, as the simulated positions' second row does.
    let stepped = out.physics.iter().zip(out.positions.iter().skip(1)).map(|(physics, joints)| {
        let joints: Vec<Vec3> = joints.iter().map(|&p| space.point(p)).collect();
        Some(FrameForces {
            residual: space.direction(physics.external_force),
            root: *joints.get(root)?,
            ground: space.direction(physics.ground_force),
            feet: feet_anchor(&joints, floor)?,
        })
    });
    Ok(Some(RunForces {
        weight,
        figure_height,
        shown_by_default: out.info.controller == ControllerKind::Torque,
        frames: std::iter::once(None).chain(stepped).collect(),
    }))
}

/// One body's collision shape in render space: a sphere when it has no half-bone vector, else
/// the capsule between `origin ± rotation · half`.
pub fn body_shape(pose: &BodyPose, space: &RenderSpace) -> PlacedShape {
    let radius = space.length(pose.radius);
    if pose.half == DVec3::ZERO {
        PlacedShape::Sphere { center: space.point(pose.origin), radius }
    } else {
        let half = pose.rotation * pose.half;
        PlacedShape::Capsule { a: space.point(pose.origin - half), b: space.point(pose.origin + half), radius }
    }
}

/// Every shape of one body with the joint it stands for: [`body_shape`] for the body's own
/// joint, then a capsule from the base point to each branch's joint (a compound body).
pub fn body_shapes(pose: &BodyPose, space: &RenderSpace) -> Vec<(usize, PlacedShape)> {
    let radius = space.length(pose.radius);
    let base = space.point(pose.origin - pose.rotation * pose.half);
    std::iter::once((pose.joint, body_shape(pose, space)))
        .chain(
            pose.branches
                .iter()
                .map(|&(joint, end)| (joint, PlacedShape::Capsule { a: base, b: space.point(pose.origin + pose.rotation * end), radius })),
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, Vec3};
    use mocapsim_bvh::UpAxis;

    #[test]
    fn capsule_ends_are_origin_plus_minus_the_rotated_half_bone() {
        let space = RenderSpace::new(UpAxis::Z, 0.5).expect("space");
        let pose = BodyPose {
            joint: 3,
            base: Some(2),
            origin: DVec3::new(0.0, 0.0, 2.0),
            rotation: DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
            half: DVec3::new(1.0, 0.0, 0.0),
            radius: 0.2,
            branches: Vec::new(),
        };
        let PlacedShape::Capsule { a, b, radius } = body_shape(&pose, &space) else {
            panic!("expected a capsule");
        };
        // Rotated half = +Y (file) = -Z (render); origin (0,0,2) file = (0,1,0) render at 0.5 m/unit.
        assert!(a.distance(Vec3::new(0.0, 1.0, 0.5)) < 1e-5, "{a}");
        assert!(b.distance(Vec3::new(0.0, 1.0, -0.5)) < 1e-5, "{b}");
        assert!((radius - 0.1).abs() < 1e-6);
        let sphere = BodyPose { half: DVec3::ZERO, base: None, ..pose.clone() };
        assert_eq!(body_shape(&sphere, &space), PlacedShape::Sphere { center: Vec3::new(0.0, 1.0, 0.0), radius: 0.1 });
    }

    #[test]
    fn a_compound_is_drawn_bone_by_bone_from_its_base_point() {
        let space = RenderSpace::new(UpAxis::Y, 1.0).expect("space");
        // Base joint at the origin, own bone to (2, 0, 0), a branch to (0, 1, 0).
        let pose = BodyPose {
            joint: 3,
            base: Some(2),
            origin: DVec3::new(1.0, 0.0, 0.0),
            rotation: DQuat::IDENTITY,
            half: DVec3::new(1.0, 0.0, 0.0),
            radius: 0.1,
            branches: vec![(4, DVec3::new(-1.0, 1.0, 0.0))],
        };
        let shapes = body_shapes(&pose, &space);
        assert_eq!(shapes.iter().map(|(j, _)| *j).collect::<Vec<_>>(), [3, 4]);
        let PlacedShape::Capsule { a, b, .. } = shapes[1].1 else { panic!("expected a capsule") };
        assert!(a.distance(Vec3::ZERO) < 1e-6 && b.distance(Vec3::new(0.0, 1.0, 0.0)) < 1e-6, "{a} {b}");
    }
}
