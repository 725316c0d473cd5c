//! The simulation's space: the capture's axes, scaled to simulation units and shifted so the
//! figure starts near the origin (f32 physics keeps its precision there).

use glam::{DVec3, Vec3};
use mocapsim_bvh::UpAxis;
use serde::{Deserialize, Serialize};

/// Conversion between file coordinates (BVH units) and simulation coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimSpace {
    /// Simulation units per BVH unit (metres per unit unless simulating in BVH units).
    pub scale: f64,
    /// The up direction (file axes).
    pub up: UpAxis,
    /// File point that maps to the simulation origin.
    pub origin: DVec3,
}

impl SimSpace {
    /// A file point in simulation coordinates.
    pub fn to_sim(&self, p: DVec3) -> Vec3 {
        ((p - self.origin) * self.scale).as_vec3()
    }

    /// A simulation point in file coordinates.
    pub fn to_file(&self, p: Vec3) -> DVec3 {
        p.as_dvec3() / self.scale + self.origin
    }

    /// A file vector (velocity, offset) in simulation units.
    pub fn vector_to_sim(&self, v: DVec3) -> Vec3 {
        (v * self.scale).as_vec3()
    }

    /// The up unit vector.
    pub fn up_vector(&self) -> Vec3 {
        self.up.vector().as_vec3()
    }
}
