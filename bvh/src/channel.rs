//! The six BVH channel kinds and the axis they act on.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Axis {
    /// The X axis.
    X,
    /// The Y axis.
    Y,
    /// The Z axis.
    Z,
}

impl Axis {
    /// 0 for X, 1 for Y, 2 for Z.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// The axis with the given index (0, 1 or 2).
    pub fn from_index(i: usize) -> Option<Axis> {
        [Axis::X, Axis::Y, Axis::Z].get(i).copied()
    }

    /// The letter `X`, `Y` or `Z`.
    pub fn letter(self) -> char {
        ['X', 'Y', 'Z'][self.index()]
    }
}

/// One animated degree of freedom of a joint, in the order the file lists it.
///
/// ```
/// use mocapsim_bvh::{Axis, Channel};
/// let c: Channel = "zROTATION".parse().unwrap();
/// assert_eq!(c, Channel::Rotation(Axis::Z));
/// assert_eq!(c.to_string(), "Zrotation");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Channel {
    /// Translation along an axis, in the file's units.
    Position(Axis),
    /// Rotation about an axis, in degrees.
    Rotation(Axis),
}

impl Channel {
    /// The axis this channel acts on.
    pub fn axis(self) -> Axis {
        match self {
            Channel::Position(a) | Channel::Rotation(a) => a,
        }
    }

    /// True for the three position channels.
    pub fn is_position(self) -> bool {
        matches!(self, Channel::Position(_))
    }

    /// True for the three rotation channels.
    pub fn is_rotation(self) -> bool {
        matches!(self, Channel::Rotation(_))
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = if self.is_position() { "position" } else { "rotation" };
        write!(f, "{}{}", self.axis().letter(), kind)
    }
}

/// The name was not one of `Xposition` … `Zrotation`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("not a BVH channel name: {0:?}")]
pub struct UnknownChannel(pub String);

impl std::str::FromStr for Channel {
    type Err = UnknownChannel;

    /// Parses a channel name case-insensitively (`Xrotation`, `XROTATION`, `xrotation`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || UnknownChannel(s.to_string());
        if s.len() != 9 {
            return Err(bad());
        }
        let axis = match s.as_bytes()[0].to_ascii_uppercase() {
            b'X' => Axis::X,
            b'Y' => Axis::Y,
            b'Z' => Axis::Z,
            _ => return Err(bad()),
        };
        let rest = &s[1..];
        if rest.eq_ignore_ascii_case("position") {
            Ok(Channel::Position(axis))
        } else if rest.eq_ignore_ascii_case("rotation") {
            Ok(Channel::Rotation(axis))
        } else {
            Err(bad())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_round_trips_in_any_case() {
        for kind in ["position", "rotation"] {
            for axis in ["X", "Y", "Z"] {
                let canonical = format!("{axis}{kind}");
                let c: Channel = canonical.to_uppercase().parse().unwrap();
                assert_eq!(c.to_string(), canonical);
                let c2: Channel = canonical.to_lowercase().parse().unwrap();
                assert_eq!(c, c2);
            }
        }
        assert!("Wrotation".parse::<Channel>().is_err());
        assert!("Xrot".parse::<Channel>().is_err());
        assert!("Xscale".parse::<Channel>().is_err());
    }
}
