//! Simulation settings edited in the side panel and passed to the backend.

use std::fmt;

/// Which physical model the simulator builds from the skeleton.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Model {
    /// Every body is simulated on its own.
    #[default]
    Independent,
    /// Bodies are joined into an articulated skeleton.
    Skeleton,
    /// Bodies joined by explicit constraints.
    Constrained,
}

impl Model {
    /// All models, in the order shown in the UI.
    pub const ALL: [Model; 3] = [Model::Independent, Model::Skeleton, Model::Constrained];

    /// Lower-case name as used on command lines and in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Model::Independent => "independent",
            Model::Skeleton => "skeleton",
            Model::Constrained => "constrained",
        }
    }

    /// Parses a name produced by [`Model::name`].
    pub fn from_name(name: &str) -> Result<Model, String> {
        Model::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("unknown model {name:?}; expected independent, skeleton or constrained"))
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Per-joint settings.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSettings {
    /// Joint name (as in the BVH file).
    pub name: String,
    /// Multiplier on the velocity gain for this joint.
    pub kv_scale: f64,
    /// Whether the controller drives this joint.
    pub controlled: bool,
    /// Whether the joint is locked rigid.
    pub locked: bool,
    /// Mass of the body attached to this joint, kg.
    pub mass: f64,
}

impl JointSettings {
    /// Defaults for a joint called `name`: controlled, unlocked, unit scale and mass.
    pub fn new(name: impl Into<String>) -> JointSettings {
        JointSettings {
            name: name.into(),
            kv_scale: 1.0,
            controlled: true,
            locked: false,
            mass: 1.0,
        }
    }
}

/// Everything that defines one simulation run.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Physical model.
    pub model: Model,
    /// Controller name, e.g. `"paper"` or the backend's default.
    pub controller: String,
    /// Force (position) gain.
    pub kf: f64,
    /// Velocity gain.
    pub kvc: f64,
    /// Filter order: odd, 3..=19.
    pub order: u32,
    /// Per-joint settings.
    pub joints: Vec<JointSettings>,
}

/// Smallest allowed [`Settings::order`].
pub const MIN_ORDER: u32 = 3;
/// Largest allowed [`Settings::order`].
pub const MAX_ORDER: u32 = 19;

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            model: Model::default(),
            controller: "default".into(),
            kf: 1.0,
            kvc: 1.0,
            order: 5,
            joints: Vec::new(),
        }
    }
}

impl Settings {
    /// Checks the ranges the UI cannot enforce by itself.
    pub fn validate(&self) -> Result<(), String> {
        if !(MIN_ORDER..=MAX_ORDER).contains(&self.order) || self.order.is_multiple_of(2) {
            return Err(format!(
                "order must be odd and in {MIN_ORDER}..={MAX_ORDER}, got {}",
                self.order
            ));
        }
        if self.controller.trim().is_empty() {
            return Err("controller name is empty".into());
        }
        for (what, v) in [("kf", self.kf), ("kvc", self.kvc)] {
            if !v.is_finite() || v < 0.0 {
                return Err(format!("{what} must be a finite number >= 0, got {v}"));
            }
        }
        for j in &self.joints {
            if !j.kv_scale.is_finite() || j.kv_scale < 0.0 {
                return Err(format!("joint {}: kv scale must be >= 0", j.name));
            }
            if !j.mass.is_finite() || j.mass <= 0.0 {
                return Err(format!("joint {}: mass must be > 0", j.name));
            }
        }
        Ok(())
    }

    /// All allowed orders, for a picker.
    pub fn allowed_orders() -> impl Iterator<Item = u32> {
        (MIN_ORDER..=MAX_ORDER).step_by(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_must_be_odd_and_in_range() {
        let mut s = Settings::default();
        assert_eq!(s.validate(), Ok(()));
        for bad in [1, 2, 4, 18, 21] {
            s.order = bad;
            assert!(s.validate().is_err(), "order {bad} accepted");
        }
        let allowed: Vec<u32> = Settings::allowed_orders().collect();
        assert_eq!(allowed.first(), Some(&3));
        assert_eq!(allowed.last(), Some(&19));
        assert_eq!(allowed.len(), 9);
    }

    #[test]
    fn joint_values_are_checked() {
        let mut s = Settings::default();
        s.joints.push(JointSettings::new("hip"));
        assert_eq!(s.validate(), Ok(()));
        s.joints[0].mass = 0.0;
        assert!(s.validate().unwrap_err().contains("hip"));
    }

    #[test]
    fn model_names_round_trip() {
        for m in Model::ALL {
            assert_eq!(Model::from_name(m.name()), Ok(m));
        }
        assert!(Model::from_name("ragdoll").is_err());
    }
}
