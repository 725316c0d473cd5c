//! The leaf-to-root Newton–Euler pass of the `torque` controller: given the force and torque
//! every body needs and the contact forces the ground is planned to give, the torque each link
//! must carry, and what is left for each root.
//!
//! For a body `c` linked to its parent at the point `q_c`, with centre of mass `x_c`, needed
//! wrench `(P_c, T_c)` (besides gravity), contact forces `g` at points `s` and child links `k`:
//!
//! ```text
//! f_c = P_c − Σ g + Σ_k f_k                                        (force through the link)
//! t_c = T_c − Σ (s − x_c) × g + Σ_k [t_k + (q_k − x_c) × f_k] − (q_c − x_c) × f_c
//! ```
//!
//! The link's constraint carries `f_c`; the controller applies `t_c` to the child and `−t_c`
//! to the parent. A root has no parent link: what it still needs, `(f, t)` by the same sums,
//! is its residual wrench.

use glam::DVec3;

/// A body's share of the pass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyNeed {
    /// Centre of mass.
    pub com: DVec3,
    /// Force needed besides gravity.
    pub force: DVec3,
    /// Torque needed about the centre of mass.
    pub torque: DVec3,
}

/// A link as the pass sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkGeometry {
    /// The body carrying the joint's point.
    pub parent: usize,
    /// The body starting at it.
    pub child: usize,
    /// The joint point (world).
    pub point: DVec3,
    /// Largest torque it may carry, or `None`.
    pub limit: Option<f64>,
    /// Whether it carries torque at all (false for a limp, uncontrolled joint).
    pub actuated: bool,
}

/// The pass's result.
#[derive(Debug, Clone, PartialEq)]
pub struct JointWrenches {
    /// The torque each link applies to its child (and the opposite to its parent).
    pub link_torques: Vec<DVec3>,
    /// Whether each link's torque was cut to its limit.
    pub limited: Vec<bool>,
    /// `(body, force, torque about its centre of mass)` still needed at each root.
    pub root_residuals: Vec<(usize, DVec3, DVec3)>,
}

/// Runs the pass. `links` must list every body's parent link at most once, and each link's
/// parent body must come before its child in body order (as a [`crate::BodyPlan`] does).
/// `contacts` are `(body, point, force)`.
pub fn joint_wrenches(needs: &[BodyNeed], links: &[LinkGeometry], contacts: &[(usize, DVec3, DVec3)]) -> JointWrenches {
    let n = needs.len();
    let mut force: Vec<DVec3> = needs.iter().map(|b| b.force).collect();
    let mut torque: Vec<DVec3> = needs.iter().map(|b| b.torque).collect();
    for &(body, point, g) in contacts {
        force[body] -= g;
        torque[body] -= (point - needs[body].com).cross(g);
    }
    let mut parent_link = vec![None; n];
    for (k, l) in links.iter().enumerate() {
        parent_link[l.child] = Some(k);
    }
    let mut link_torques = vec![DVec3::ZERO; links.len()];
    let mut limited = vec![false; links.len()];
    let mut root_residuals = Vec::new();
    for c in (0..n).rev() {
        let Some(k) = parent_link[c] else {
            root_residuals.push((c, force[c], torque[c]));
            continue;
        };
        let link = links[k];
        let f = force[c];
        let mut t = if link.actuated { torque[c] - (link.point - needs[c].com).cross(f) } else { DVec3::ZERO };
        if let Some(limit) = link.limit
            && t.length() > limit
        {
            t = t.normalize_or_zero() * limit;
            limited[k] = true;
        }
        link_torques[k] = t;
        let p = link.parent;
        force[p] += f;
        torque[p] += t + (link.point - needs[p].com).cross(f);
    }
    root_residuals.reverse();
    JointWrenches { link_torques, limited, root_residuals }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-body chain: the residual at the root is the whole figure's need, moved to the
    /// root's centre of mass, and the child gets exactly its own need.
    #[test]
    fn the_root_residual_is_the_whole_need_and_the_child_gets_its_own() {
        let needs = [
            BodyNeed { com: DVec3::ZERO, force: DVec3::new(0.0, 10.0, 0.0), torque: DVec3::new(0.0, 0.0, 1.0) },
            BodyNeed { com: DVec3::new(1.0, 0.0, 0.0), force: DVec3::new(0.0, 5.0, 2.0), torque: DVec3::new(0.5, 0.0, 0.0) },
        ];
        let link = LinkGeometry { parent: 0, child: 1, point: DVec3::new(0.5, 0.0, 0.0), limit: None, actuated: true };
        let out = joint_wrenches(&needs, &[link], &[]);
        let (root, rf, rt) = out.root_residuals[0];
        assert_eq!(root, 0);
        assert!((rf - DVec3::new(0.0, 15.0, 2.0)).length() < 1e-12);
        let whole_torque = needs[0].torque + needs[1].torque + (needs[1].com - needs[0].com).cross(needs[1].force);
        assert!((rt - whole_torque).length() < 1e-12, "{rt} vs {whole_torque}");
        // The child's net: link force f = P₁ at the point, plus t.
        let t = out.link_torques[0];
        let net_torque = t + (link.point - needs[1].com).cross(needs[1].force);
        assert!((net_torque - needs[1].torque).length() < 1e-12);
    }

    #[test]
    fn contacts_and_limits_reduce_what_is_passed_up() {
        let needs = [
            BodyNeed { com: DVec3::new(0.0, 1.0, 0.0), force: DVec3::ZERO, torque: DVec3::ZERO },
            BodyNeed { com: DVec3::new(0.0, 0.5, 0.0), force: DVec3::new(0.0, 100.0, 0.0), torque: DVec3::ZERO },
        ];
        let link = LinkGeometry { parent: 0, child: 1, point: DVec3::new(0.0, 0.75, 0.0), limit: Some(1.0), actuated: true };
        let out = joint_wrenches(&needs, &[link], &[(1, DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 100.0, 0.0))]);
        assert!(out.root_residuals[0].1.length() < 1e-12);
        let bent = [needs[0], BodyNeed { force: DVec3::new(50.0, 0.0, 0.0), ..needs[1] }];
        let out = joint_wrenches(&bent, &[link], &[]);
        assert!(out.limited[0] && (out.link_torques[0].length() - 1.0).abs() < 1e-12);
    }
}
