//! [`SimConfig::validate`]: every check of a configuration that needs no capture, so the CLI,
//! the tuner and the viewer refuse a bad value before any file is read. The checks that need
//! the capture (joint names, frame ranges) are [`crate::RunSetup::new`]'s.

use crate::central_difference::{ORDERS, is_valid_order};
use crate::config::{BodyModel, ControllerKind, SimConfig, critical_kp};
use crate::setup::MAX_SUBSTEPS;

/// What is wrong with a number.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum NumberError {
    /// NaN or infinite.
    #[error("must be a finite number, got {0}")]
    NotFinite(f64),
    /// Zero, negative, NaN or infinite where a positive number is needed.
    #[error("must be a positive number, got {0}")]
    NotPositive(f64),
    /// Below zero where zero is the least allowed.
    #[error("must not be negative, got {0}")]
    Negative(f64),
}

/// A setting that is wrong whatever the capture; each variant names its configuration key
/// (the scenario key, which is the flag's name with `_` for `-`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingError {
    /// `controller = "torque"` with a model other than `constrained`.
    #[error(
        "controller: `torque` needs the constrained model (got `{}`): joint torques act between linked bodies, and only the constrained model links them",
        .0.name()
    )]
    TorqueNeedsConstrained(BodyModel),
    /// `body_mass`.
    #[error("body_mass: {0}")]
    BodyMass(NumberError),
    /// `torque_limit` (the `--max-torque` flag).
    #[error("torque_limit: {0}")]
    TorqueLimit(NumberError),
    /// `target_smoothing`.
    #[error("target_smoothing: {0}")]
    TargetSmoothing(NumberError),
    /// `kf`.
    #[error("kf: {0}")]
    Kf(NumberError),
    /// `kvc`.
    #[error("kvc: {0}")]
    Kvc(NumberError),
    /// `kp`, given or `Kf²/4` of a given `kf`.
    #[error("kp: {0}")]
    Kp(NumberError),
    /// `order`, the points of ∇(n).
    #[error("order: must be odd and from {first} to {last}, got {0}", first = ORDERS.start(), last = ORDERS.end())]
    Order(usize),
    /// `unit_scale`.
    #[error("unit_scale: {0}")]
    UnitScale(NumberError),
    /// `gravity` not finite.
    #[error("gravity: {0}")]
    Gravity(NumberError),
    /// `gravity` below zero.
    #[error("gravity: is a magnitude along the down direction; give it as a positive number (0 turns gravity off)")]
    GravityNegative(f64),
    /// `friction` not finite.
    #[error("friction: {0}")]
    Friction(NumberError),
    /// `friction` below zero.
    #[error("friction: must not be negative")]
    FrictionNegative(f64),
    /// `floor` (checked only with the ground on, the only time it is read).
    #[error("floor: {0}")]
    Floor(NumberError),
    /// `substeps` outside `1..=MAX_SUBSTEPS`.
    #[error("substeps: must be from 1 to {MAX_SUBSTEPS}, got {0}")]
    Substeps(usize),
    /// One of `masses`.
    #[error("masses.{joint}: {error}")]
    Mass {
        /// The joint named.
        joint: String,
        /// What is wrong.
        error: NumberError,
    },
    /// One of `max_torque`.
    #[error("max_torque.{joint}: {error}")]
    MaxTorque {
        /// The joint named.
        joint: String,
        /// What is wrong.
        error: NumberError,
    },
    /// The `kv` of a `scale` entry.
    #[error("scale[{index}].kv: {error}")]
    ScaleKv {
        /// The entry's position in `scale`.
        index: usize,
        /// What is wrong.
        error: NumberError,
    },
}

impl SettingError {
    /// The configuration key at fault, as the message starts (`kf`, `masses.LeftFoot`, …).
    pub fn key(&self) -> String {
        use SettingError as E;
        let key = match self {
            E::TorqueNeedsConstrained(_) => "controller",
            E::BodyMass(_) => "body_mass",
            E::TorqueLimit(_) => "torque_limit",
            E::TargetSmoothing(_) => "target_smoothing",
            E::Kf(_) => "kf",
            E::Kvc(_) => "kvc",
            E::Kp(_) => "kp",
            E::Order(_) => "order",
            E::UnitScale(_) => "unit_scale",
            E::Gravity(_) | E::GravityNegative(_) => "gravity",
            E::Friction(_) | E::FrictionNegative(_) => "friction",
            E::Floor(_) => "floor",
            E::Substeps(_) => "substeps",
            E::Mass { joint, .. } => return format!("masses.{joint}"),
            E::MaxTorque { joint, .. } => return format!("max_torque.{joint}"),
            E::ScaleKv { index, .. } => return format!("scale[{index}].kv"),
        };
        key.to_string()
    }
}

fn finite(v: f64) -> Result<(), NumberError> {
    if v.is_finite() { Ok(()) } else { Err(NumberError::NotFinite(v)) }
}

fn positive(v: f64) -> Result<(), NumberError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(NumberError::NotPositive(v)) }
}

fn non_negative(v: f64) -> Result<(), NumberError> {
    finite(v)?;
    if v < 0.0 { Err(NumberError::Negative(v)) } else { Ok(()) }
}

/// `Ok` unless `v` is set and `check` refuses it.
fn given(v: Option<f64>, check: fn(f64) -> Result<(), NumberError>) -> Result<(), NumberError> {
    v.map_or(Ok(()), check)
}

/// A positive `kf`: also what [`crate::RunSetup::new`] asks of the default `kf`, which follows
/// the capture's frame time.
pub(crate) fn check_kf(kf: f64) -> Result<(), SettingError> {
    positive(kf).map_err(SettingError::Kf)
}

impl SimConfig {
    /// Checks every setting that can be judged without the capture; the first one wrong is the
    /// error. [`crate::run`] and [`crate::RunSetup::new`] call it, and so do the CLI and the
    /// viewer before they read the capture.
    ///
    /// ```
    /// use mocapsim_sim::{SettingError, SimConfig};
    /// assert_eq!(SimConfig::default().validate(), Ok(()));
    /// let e = SimConfig { order: Some(4), ..SimConfig::default() }.validate().unwrap_err();
    /// assert_eq!(e, SettingError::Order(4));
    /// assert_eq!(e.to_string(), "order: must be odd and from 3 to 19, got 4");
    /// ```
    pub fn validate(&self) -> Result<(), SettingError> {
        use SettingError as E;
        if self.controller == ControllerKind::Torque && self.model != BodyModel::Constrained {
            return Err(E::TorqueNeedsConstrained(self.model));
        }
        positive(self.body_mass).map_err(E::BodyMass)?;
        given(self.torque_limit, positive).map_err(E::TorqueLimit)?;
        given(self.target_smoothing, non_negative).map_err(E::TargetSmoothing)?;
        if let Some(kf) = self.kf {
            check_kf(kf)?;
        }
        given(self.kvc, finite).map_err(E::Kvc)?;
        // Without a `kp`, a given `kf` sets it; a huge `kf` makes it infinite.
        given(self.kp.or(self.kf.map(critical_kp)), non_negative).map_err(E::Kp)?;
        if let Some(n) = self.order.filter(|&n| !is_valid_order(n)) {
            return Err(E::Order(n));
        }
        given(self.unit_scale, positive).map_err(E::UnitScale)?;
        finite(self.gravity).map_err(E::Gravity)?;
        if self.gravity < 0.0 {
            return Err(E::GravityNegative(self.gravity));
        }
        finite(self.friction).map_err(E::Friction)?;
        if self.friction < 0.0 {
            return Err(E::FrictionNegative(self.friction));
        }
        if let Some(k) = self.substeps.filter(|k| !(1..=MAX_SUBSTEPS).contains(k)) {
            return Err(E::Substeps(k));
        }
        for (joint, &m) in &self.masses {
            positive(m).map_err(|error| E::Mass { joint: joint.clone(), error })?;
        }
        for (joint, &t) in &self.max_torque {
            positive(t).map_err(|error| E::MaxTorque { joint: joint.clone(), error })?;
        }
        for (index, s) in self.scale.iter().enumerate() {
            finite(s.kv).map_err(|error| E::ScaleKv { index, error })?;
        }
        if self.ground {
            given(self.floor, finite).map_err(E::Floor)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::KvScale;

    /// Every message starts with the key, so a reader finds the setting to fix.
    #[test]
    fn messages_start_with_their_key() {
        let bad = [
            SimConfig { kf: Some(0.0), ..SimConfig::default() },
            SimConfig { kvc: Some(f64::NAN), ..SimConfig::default() },
            SimConfig { kf: Some(1e200), ..SimConfig::default() },
            SimConfig { gravity: -1.0, ..SimConfig::default() },
            SimConfig { friction: -1.0, ..SimConfig::default() },
            SimConfig { masses: [("Head".to_string(), 0.0)].into(), ..SimConfig::default() },
            SimConfig { max_torque: [("Neck".to_string(), -1.0)].into(), ..SimConfig::default() },
            SimConfig { scale: vec![KvScale { joint: "Head".into(), kv: f64::INFINITY, frames: None }], ..SimConfig::default() },
            SimConfig { controller: ControllerKind::Torque, model: BodyModel::Skeleton, ..SimConfig::default() },
        ];
        let keys = ["kf", "kvc", "kp", "gravity", "friction", "masses.Head", "max_torque.Neck", "scale[0].kv", "controller"];
        for (config, key) in bad.iter().zip(keys) {
            let e = config.validate().unwrap_err();
            assert_eq!(e.key(), key);
            assert!(e.to_string().starts_with(&format!("{key}: ")), "{e}");
        }
    }

    /// The rules the CLI has always applied: a negative `kvc` or `kv` is run as given (the
    /// viewer once refused them), `kf = 0` is refused (the viewer once accepted it).
    #[test]
    fn the_rules_are_the_cli_s() {
        let ok = SimConfig { kvc: Some(-2.0), scale: vec![KvScale { joint: "Head".into(), kv: -1.0, frames: None }], ..SimConfig::default() };
        assert_eq!(ok.validate(), Ok(()));
        assert_eq!(SimConfig { kf: Some(0.0), ..SimConfig::default() }.validate(), Err(SettingError::Kf(NumberError::NotPositive(0.0))));
        assert_eq!(SimConfig { kp: Some(0.0), ..SimConfig::default() }.validate(), Ok(()));
        assert_eq!(SimConfig { gravity: 0.0, friction: 0.0, ..SimConfig::default() }.validate(), Ok(()));
        // The floor is read only with the ground on.
        assert_eq!(SimConfig { floor: Some(f64::NAN), ground: false, ..SimConfig::default() }.validate(), Ok(()));
        assert!(SimConfig { floor: Some(f64::NAN), ..SimConfig::default() }.validate().is_err());
    }
}
