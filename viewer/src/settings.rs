//! The simulation settings the side panel edits: a [`SimConfig`], read and written per joint.
//!
//! A [`SimConfig`] keeps per-joint settings as name lists (`uncontrolled`, `locked`), a map
//! (`masses`) and velocity-scale entries (`scale`). The panel shows them as one row per joint;
//! these functions translate between the two, touching only what the user changed, so a
//! configuration loaded from a scenario file keeps everything the panel does not show.

use mocapsim_sim::{BodyModel, ControllerKind, KvScale, SimConfig, config, valid_orders};

/// Body models, in the order the panel lists them.
pub const MODELS: [BodyModel; 3] = [BodyModel::Independent, BodyModel::Skeleton, BodyModel::Constrained];

/// Controllers, in the order the panel lists them.
pub const CONTROLLERS: [ControllerKind; 3] = [ControllerKind::Pd, ControllerKind::Paper, ControllerKind::Torque];

/// Mass of a body the configuration does not name (see [`SimConfig::masses`]), kg.
pub const DEFAULT_MASS: f64 = config::DEFAULT_SEGMENT_MASS;

/// Velocity scale of a joint without a whole-capture [`KvScale`] entry.
pub const DEFAULT_KV: f64 = 1.0;

/// All allowed central-difference orders, for a picker.
pub fn allowed_orders() -> impl Iterator<Item = usize> {
    valid_orders()
}

/// The whole-capture velocity scale of `joint` (entries limited to frame ranges are not included).
pub fn kv_scale(config: &SimConfig, joint: &str) -> f64 {
    config.scale.iter().filter(|s| s.joint == joint && s.frames.is_none()).map(|s| s.kv).product()
}

/// Whether `joint` has velocity scales limited to frame ranges (the panel shows but does not edit them).
pub fn has_ranged_scale(config: &SimConfig, joint: &str) -> bool {
    config.scale.iter().any(|s| s.joint == joint && s.frames.is_some())
}

/// Sets the whole-capture velocity scale of `joint`: replaces its whole-capture entries with one
/// (none at all for [`DEFAULT_KV`]), keeping ranged entries and the order of the others.
pub fn set_kv_scale(config: &mut SimConfig, joint: &str, kv: f64) {
    let first = config.scale.iter().position(|s| s.joint == joint && s.frames.is_none());
    let entry = KvScale { joint: joint.to_string(), kv, frames: None };
    let mut kept = Vec::with_capacity(config.scale.len() + 1);
    for (i, s) in config.scale.drain(..).enumerate() {
        if s.joint == joint && s.frames.is_none() {
            if Some(i) == first && kv != DEFAULT_KV {
                kept.push(entry.clone());
            }
        } else {
            kept.push(s);
        }
    }
    if first.is_none() && kv != DEFAULT_KV {
        kept.push(entry);
    }
    config.scale = kept;
}

/// Whether the controller drives `joint`'s body.
pub fn is_controlled(config: &SimConfig, joint: &str) -> bool {
    !config.uncontrolled.iter().any(|j| j == joint)
}

/// Adds `joint` to or removes it from [`SimConfig::uncontrolled`].
pub fn set_controlled(config: &mut SimConfig, joint: &str, controlled: bool) {
    set_listed(&mut config.uncontrolled, joint, !controlled);
}

/// Whether the bodies meeting at `joint` are welded.
pub fn is_locked(config: &SimConfig, joint: &str) -> bool {
    config.locked.iter().any(|j| j == joint)
}

/// Adds `joint` to or removes it from [`SimConfig::locked`].
pub fn set_locked(config: &mut SimConfig, joint: &str, locked: bool) {
    set_listed(&mut config.locked, joint, locked);
}

/// Mass of `joint`'s body, kg: the one set in `config`, else what the last run gave it
/// (`run`: `Some(Some(m))` a body of `m` kg, e.g. de Leva's share under `torque`; `Some(None)` no
/// body of its own, so 0 kg), else (no run yet) [`DEFAULT_MASS`].
pub fn mass(config: &SimConfig, joint: &str, run: Option<Option<f64>>) -> f64 {
    config.masses.get(joint).copied().unwrap_or(match run {
        Some(own) => own.unwrap_or(0.0),
        None => DEFAULT_MASS,
    })
}

/// Sets the mass of `joint`'s body (`has_body`), or the point mass of a joint without one.
/// Under `pd` and `paper`, whose bodies weigh [`DEFAULT_MASS`] unless set, that mass on a body
/// removes the entry; every other value is kept (under `torque` a body's default is de Leva's
/// share, and a bodiless joint's is no mass at all).
pub fn set_mass(config: &mut SimConfig, joint: &str, mass: f64, has_body: bool) {
    if mass == DEFAULT_MASS && has_body && config.controller != ControllerKind::Torque {
        config.masses.remove(joint);
    } else {
        config.masses.insert(joint.to_string(), mass);
    }
}

fn set_listed(list: &mut Vec<String>, joint: &str, listed: bool) {
    let present = list.iter().any(|j| j == joint);
    if listed && !present {
        list.push(joint.to_string());
    } else if !listed && present {
        list.retain(|j| j != joint);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_picker_offers_every_valid_order() {
        let allowed: Vec<usize> = allowed_orders().collect();
        assert_eq!(allowed, vec![3, 5, 7, 9, 11, 13, 15, 17, 19]);
        for o in allowed {
            assert_eq!(SimConfig { order: Some(o), ..SimConfig::default() }.validate(), Ok(()));
        }
    }

    #[test]
    fn kv_scale_edits_only_the_whole_capture_entry() {
        let mut c = SimConfig::default();
        c.scale.push(KvScale { joint: "LeftFoot".into(), kv: 1.5, frames: Some([10, 20]) });
        assert_eq!(kv_scale(&c, "LeftFoot"), 1.0);
        assert!(has_ranged_scale(&c, "LeftFoot"));
        set_kv_scale(&mut c, "LeftFoot", 0.8);
        assert_eq!(kv_scale(&c, "LeftFoot"), 0.8);
        assert_eq!(c.scale.len(), 2, "ranged entry kept: {:?}", c.scale);
        set_kv_scale(&mut c, "LeftFoot", 0.5);
        assert_eq!(c.scale.len(), 2);
        assert_eq!(kv_scale(&c, "LeftFoot"), 0.5);
        set_kv_scale(&mut c, "LeftFoot", DEFAULT_KV);
        assert_eq!(c.scale, vec![KvScale { joint: "LeftFoot".into(), kv: 1.5, frames: Some([10, 20]) }]);
    }

    #[test]
    fn duplicate_whole_capture_entries_collapse_to_one() {
        let mut c = SimConfig::default();
        for kv in [2.0, 3.0] {
            c.scale.push(KvScale { joint: "Head".into(), kv, frames: None });
        }
        assert_eq!(kv_scale(&c, "Head"), 6.0, "the simulator multiplies them");
        set_kv_scale(&mut c, "Head", 4.0);
        assert_eq!(c.scale, vec![KvScale { joint: "Head".into(), kv: 4.0, frames: None }]);
    }

    #[test]
    fn switches_and_masses_round_trip() {
        let mut c = SimConfig::default();
        assert!(is_controlled(&c, "Head") && !is_locked(&c, "Head"));
        set_controlled(&mut c, "Head", false);
        set_controlled(&mut c, "Head", false);
        assert_eq!(c.uncontrolled, vec!["Head".to_string()]);
        set_locked(&mut c, "Neck", true);
        assert!(is_locked(&c, "Neck"));
        set_controlled(&mut c, "Head", true);
        set_locked(&mut c, "Neck", false);
        assert!(c.uncontrolled.is_empty() && c.locked.is_empty());
        set_mass(&mut c, "Hips", 12.5, true);
        assert_eq!(mass(&c, "Hips", None), 12.5);
        assert_eq!(mass(&c, "Head", None), DEFAULT_MASS);
        set_mass(&mut c, "Hips", DEFAULT_MASS, true);
        assert!(c.masses.is_empty());
        // A joint without a body adds no mass unless set: 1 kg set there is a point mass.
        set_mass(&mut c, "LHipJoint", DEFAULT_MASS, false);
        assert_eq!(mass(&c, "LHipJoint", Some(None)), DEFAULT_MASS);
    }

    #[test]
    fn an_unset_mass_is_the_one_the_run_used() {
        // Under `torque` a thigh weighs de Leva's share, not 1 kg: that is what the row shows
        // until a mass is set, and a mass of 1 kg set there is kept (it is not the default).
        let mut c = SimConfig { controller: ControllerKind::Torque, ..SimConfig::default() };
        assert_eq!(mass(&c, "LeftUpLeg", Some(Some(7.0))), 7.0);
        set_mass(&mut c, "LeftUpLeg", 7.5, true);
        assert_eq!(mass(&c, "LeftUpLeg", Some(Some(7.0))), 7.5);
        set_mass(&mut c, "LeftUpLeg", DEFAULT_MASS, true);
        assert_eq!(mass(&c, "LeftUpLeg", Some(Some(7.0))), DEFAULT_MASS);
        // A zero-length joint has no body: it adds no mass unless one is set.
        assert_eq!(mass(&c, "LHipJoint", Some(None)), 0.0);
        assert_eq!(mass(&c, "LHipJoint", None), DEFAULT_MASS);
    }
}
