//! Segment masses for the `torque` controller: de Leva's (1996) adjustment of Zatsiorsky's
//! segment parameters (male values), as fractions of the figure's total mass.
//!
//! A body is classified by the name of the joint its bone starts from (the bone `a → b` of a
//! capsule is the segment named by `a`: CMU's `LeftUpLeg → LeftLeg` is the thigh), by
//! keywords that BVH exporters share (`UpLeg`/`Thigh`, `Leg`/`Shin`/`Knee`, `Foot`/`Toe`,
//! `ForeArm`/`Elbow`, `Arm`, `Hand`/`Finger`/`Thumb`, `Neck`/`Head`; everything else is
//! trunk). Each class's mass (the segment fraction times the number of such segments a figure
//! has: two thighs, one head) is split over its bodies in proportion to their bone lengths,
//! and the whole is scaled so the bodies add up to the figure's mass exactly (a rig without,
//! say, a head body gives the head's share to the others in proportion).

/// A body segment class of de Leva's table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Segment {
    /// Head and neck.
    Head,
    /// Trunk (pelvis, spine, chest, clavicles).
    Trunk,
    /// Upper arm.
    UpperArm,
    /// Forearm.
    Forearm,
    /// Hand and fingers.
    Hand,
    /// Thigh.
    Thigh,
    /// Shank.
    Shank,
    /// Foot and toes.
    Foot,
}

impl Segment {
    /// Every class.
    pub const ALL: [Segment; 8] =
        [Segment::Head, Segment::Trunk, Segment::UpperArm, Segment::Forearm, Segment::Hand, Segment::Thigh, Segment::Shank, Segment::Foot];

    /// de Leva's mass fraction of one such segment (male).
    pub fn fraction(self) -> f64 {
        match self {
            Segment::Head => 0.0694,
            Segment::Trunk => 0.4346,
            Segment::UpperArm => 0.0271,
            Segment::Forearm => 0.0162,
            Segment::Hand => 0.0061,
            Segment::Thigh => 0.1416,
            Segment::Shank => 0.0433,
            Segment::Foot => 0.0137,
        }
    }

    /// How many of the segment a figure has.
    pub fn count(self) -> f64 {
        match self {
            Segment::Head | Segment::Trunk => 1.0,
            _ => 2.0,
        }
    }

    /// The class of a segment named after the joint its bone starts from.
    pub fn of_joint(name: &str) -> Segment {
        let n = name.to_ascii_lowercase();
        let has = |keys: &[&str]| keys.iter().any(|k| n.contains(k));
        if has(&["hand", "finger", "thumb", "index", "middle", "ring", "pinky", "wrist", "palm"]) {
            Segment::Hand
        } else if has(&["forearm", "lowerarm", "elbow", "lowarm"]) {
            Segment::Forearm
        } else if has(&["foot", "toe", "ankle", "heel"]) {
            Segment::Foot
        } else if has(&["upleg", "thigh", "upperleg"]) {
            Segment::Thigh
        } else if has(&["leg", "shin", "knee", "calf", "lowleg"]) {
            Segment::Shank
        } else if has(&["neck", "head"]) {
            Segment::Head
        } else if has(&["collar", "clavicle", "shoulder"]) {
            Segment::Trunk
        } else if has(&["arm", "humerus"]) {
            Segment::UpperArm
        } else {
            Segment::Trunk
        }
    }
}

/// Masses (kg) for bodies given as `(segment class, bone length)`, adding up to `total`.
/// Bodies of zero length share their class's mass equally with the others.
pub fn segment_masses(bodies: &[(Segment, f64)], total: f64) -> Vec<f64> {
    let class_length = |c: Segment| bodies.iter().filter(|b| b.0 == c).map(|b| b.1).sum::<f64>();
    let class_count = |c: Segment| bodies.iter().filter(|b| b.0 == c).count() as f64;
    let raw: Vec<f64> = bodies
        .iter()
        .map(|&(c, len)| {
            let share = c.fraction() * c.count();
            let l = class_length(c);
            if l > 0.0 { share * len / l } else { share / class_count(c) }
        })
        .collect();
    let sum: f64 = raw.iter().sum();
    if sum <= 0.0 {
        return vec![total / bodies.len().max(1) as f64; bodies.len()];
    }
    raw.iter().map(|m| m * total / sum).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn de_levas_fractions_add_up_to_one_figure() {
        let total: f64 = Segment::ALL.iter().map(|s| s.fraction() * s.count()).sum();
        assert!((total - 1.0).abs() < 1e-3, "{total}");
    }

    #[test]
    fn cmu_names_fall_in_their_segments() {
        assert_eq!(Segment::of_joint("LeftUpLeg"), Segment::Thigh);
        assert_eq!(Segment::of_joint("LeftLeg"), Segment::Shank);
        assert_eq!(Segment::of_joint("RightFoot"), Segment::Foot);
        assert_eq!(Segment::of_joint("LeftArm"), Segment::UpperArm);
        assert_eq!(Segment::of_joint("LeftForeArm"), Segment::Forearm);
        assert_eq!(Segment::of_joint("LeftHandIndex1"), Segment::Hand);
        assert_eq!(Segment::of_joint("LeftShoulder"), Segment::Trunk);
        assert_eq!(Segment::of_joint("Neck1"), Segment::Head);
        assert_eq!(Segment::of_joint("Spine1"), Segment::Trunk);
        assert_eq!(Segment::of_joint("rShin"), Segment::Shank);
        assert_eq!(Segment::of_joint("lThigh"), Segment::Thigh);
    }

    #[test]
    fn masses_split_by_length_and_add_up() {
        let m = segment_masses(&[(Segment::Trunk, 1.0), (Segment::Trunk, 3.0), (Segment::Thigh, 1.0), (Segment::Thigh, 1.0)], 70.0);
        assert!((m.iter().sum::<f64>() - 70.0).abs() < 1e-9);
        assert!((m[1] / m[0] - 3.0).abs() < 1e-9);
        assert!((m[2] - m[3]).abs() < 1e-12);
        let trunk = m[0] + m[1];
        let thighs = m[2] + m[3];
        assert!((trunk / thighs - 0.4346 / (2.0 * 0.1416)).abs() < 1e-9);
    }
}
