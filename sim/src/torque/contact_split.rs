//! The per-frame contact problem of the `torque` controller: split the wrench the whole figure
//! needs between ground contact forces (each inside its friction cone) and a residual wrench
//! on the root, with the residual as small as it can be.
//!
//! With `W_F`, `W_T` the force and the torque about the reference point `x` that the figure's
//! bodies need besides gravity, contact points `s_k` with forces `g_k`, and the residual
//! `(R_F, R_T)`:
//!
//! ```text
//! minimise   |R_F|²/(Mg)² + |R_T|²/(MgH)² + ε·Σ|g_k|²/(Mg)² + λ·Σ |t_k|²/(n_k·Mg)
//! subject to Σ g_k + R_F = W_F
//!            Σ (s_k − x) × g_k + R_T = W_T
//!            ‖t_k‖ ≤ μ·n_k        (friction cone about the ground normal n)
//! ```
//!
//! with `n_k = n·g_k` and `t_k = g_k − n_k·n` a contact's normal and tangential parts: a
//! second-order cone program (the lean term `|t|²/n` through an auxiliary bound `l_k` and the
//! rotated cone `l_k·n_k ≥ |t_k|²`), solved by Clarabel (an interior-point conic solver).
//! Forces are scaled by the figure's weight `Mg` and lever arms by its height `H` so the problem
//! is well conditioned at any unit scale; the small `ε` makes the split unique and the lean
//! weight `λ` shares tangential force in proportion to the normal load.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use glam::DVec3;

/// Weight of the contact forces' size in the objective, relative to the residual's.
pub const CONTACT_REGULARISATION: f64 = 1e-4;

/// Weight `λ` of each contact's lean `|t_k|²/n_k` (its tangential force squared over its normal
/// force, both in units of the weight) in the objective. With it the contacts share a
/// tangential need in proportion to the load they carry, so a foot that is landing or lifting
/// off is not asked for the friction of a loaded one: it skidded when it was (02_01's skating
/// 2.0 → 1.5 mm per frame; docs/results.md, section 6). 1e-2 leaves the residual as it was;
/// 1 also shares the load itself differently and takes 2.3–2.9× the residual.
pub const LEAN_WEIGHT: f64 = 1e-2;

/// The conic solver's gap and feasibility tolerances (the problem is scaled to the weight).
pub const SOLVER_TOLERANCE: f64 = 1e-6;

/// A point where a body touches the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// The body touching.
    pub body: usize,
    /// The point on the ground (simulation coordinates).
    pub point: DVec3,
}

/// The problem's data besides the contacts.
#[derive(Debug, Clone, Copy)]
pub struct SplitProblem {
    /// Force the figure needs besides gravity.
    pub force: DVec3,
    /// Torque it needs about `reference`.
    pub torque: DVec3,
    /// The point torques are taken about.
    pub reference: DVec3,
    /// Ground normal (unit).
    pub normal: DVec3,
    /// Friction coefficient.
    pub friction: f64,
    /// The figure's weight `M·g` (force scale).
    pub weight: f64,
    /// The figure's height (lever-arm scale).
    pub height: f64,
}

/// The solution: a force per contact point, and what is left for the root.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchSplit {
    /// Force on each contact point, in the order given.
    pub contact_forces: Vec<DVec3>,
    /// Residual force.
    pub residual_force: DVec3,
    /// Residual torque about the reference point.
    pub residual_torque: DVec3,
}

impl WrenchSplit {
    /// Everything on the root: no contact carries anything.
    pub fn all_residual(problem: &SplitProblem, contacts: usize) -> WrenchSplit {
        WrenchSplit { contact_forces: vec![DVec3::ZERO; contacts], residual_force: problem.force, residual_torque: problem.torque }
    }
}

/// A dense matrix in Clarabel's compressed-column form (zeros left out).
fn csc(rows: usize, cols: usize, dense: &[f64]) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(cols + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for c in 0..cols {
        for r in 0..rows {
            let v = dense[r * cols + c];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

/// Two unit vectors completing `n` to an orthonormal frame.
fn tangents(n: DVec3) -> (DVec3, DVec3) {
    let t1 = n.any_orthonormal_vector();
    (t1, n.cross(t1))
}

/// Solves the contact problem; falls back to putting everything on the root when there is no
/// contact or the solver does not converge.
pub fn split_wrench(problem: &SplitProblem, contacts: &[ContactPoint]) -> WrenchSplit {
    let k = contacts.len();
    if k == 0 || problem.weight <= 0.0 || problem.height <= 0.0 {
        return WrenchSplit::all_residual(problem, k);
    }
    let (fs, ls) = (problem.weight, problem.height);
    // Variables: the contact forces, the residual force and torque, one lean bound per contact.
    let n_vars = 4 * k + 6;
    let (rf, rt, lean) = (3 * k, 3 * k + 3, 3 * k + 6);
    // Objective.
    let mut p = vec![0.0; n_vars * n_vars];
    for i in 0..lean {
        p[i * n_vars + i] = if i < rf { 2.0 * CONTACT_REGULARISATION } else { 2.0 };
    }
    let mut q = vec![0.0; n_vars];
    q[lean..].iter_mut().for_each(|v| *v = LEAN_WEIGHT);
    // Constraints: 6 equalities, then a friction 3-cone per contact, then a lean 4-cone per contact.
    let rows = 6 + 7 * k;
    let mut a = vec![0.0; rows * n_vars];
    let mut b = vec![0.0; rows];
    let set = |a: &mut Vec<f64>, r: usize, c: usize, v: f64| a[r * n_vars + c] = v;
    let (wf, wt) = (problem.force / fs, problem.torque / (fs * ls));
    for axis in 0..3 {
        b[axis] = wf[axis];
        b[3 + axis] = wt[axis];
        set(&mut a, axis, rf + axis, 1.0);
        set(&mut a, 3 + axis, rt + axis, 1.0);
    }
    let (t1, t2) = tangents(problem.normal);
    for (i, c) in contacts.iter().enumerate() {
        let d = (c.point - problem.reference) / ls;
        for axis in 0..3 {
            set(&mut a, axis, 3 * i + axis, 1.0);
        }
        // (d × g) as a matrix acting on g: rows of the cross-product matrix [d]×.
        let cross = [[0.0, -d.z, d.y], [d.z, 0.0, -d.x], [-d.y, d.x, 0.0]];
        for (r, row) in cross.iter().enumerate() {
            for (col, v) in row.iter().enumerate() {
                set(&mut a, 3 + r, 3 * i + col, *v);
            }
        }
        let cone_rows = [problem.normal * problem.friction, t1, t2];
        for (r, dir) in cone_rows.iter().enumerate() {
            for axis in 0..3 {
                set(&mut a, 6 + 3 * i + r, 3 * i + axis, -dir[axis]);
            }
        }
        // Lean: ‖(s − g_n, 2·g_t)‖ ≤ s + g_n, i.e. s ≥ |g_t|²/g_n.
        let row = 6 + 3 * k + 4 * i;
        set(&mut a, row, lean + i, -1.0);
        set(&mut a, row + 1, lean + i, -1.0);
        for axis in 0..3 {
            set(&mut a, row, 3 * i + axis, -problem.normal[axis]);
            set(&mut a, row + 1, 3 * i + axis, problem.normal[axis]);
            set(&mut a, row + 2, 3 * i + axis, -2.0 * t1[axis]);
            set(&mut a, row + 3, 3 * i + axis, -2.0 * t2[axis]);
        }
    }
    let mut cones: Vec<SupportedConeT<f64>> = vec![SupportedConeT::ZeroConeT(6)];
    cones.extend((0..k).map(|_| SupportedConeT::SecondOrderConeT(3)));
    cones.extend((0..k).map(|_| SupportedConeT::SecondOrderConeT(4)));
    // Forces to 1e-6 of the weight are far below what the contacts resolve; the default 1e-8
    // costs iterations for nothing.
    let settings = DefaultSettings {
        verbose: false,
        max_iter: 60,
        tol_gap_abs: SOLVER_TOLERANCE,
        tol_gap_rel: SOLVER_TOLERANCE,
        tol_feas: SOLVER_TOLERANCE,
        ..DefaultSettings::default()
    };
    let Ok(mut solver) = DefaultSolver::new(&csc(n_vars, n_vars, &p), &q, &csc(rows, n_vars, &a), &b, &cones, settings) else {
        return WrenchSplit::all_residual(problem, k);
    };
    solver.solve();
    let x = &solver.solution.x;
    let usable = matches!(solver.solution.status, SolverStatus::Solved | SolverStatus::AlmostSolved) && x.iter().all(|v| v.is_finite());
    if !usable {
        return WrenchSplit::all_residual(problem, k);
    }
    let v3 = |i: usize| DVec3::new(x[i], x[i + 1], x[i + 2]);
    let contact_forces: Vec<DVec3> = (0..k).map(|i| v3(3 * i) * fs).collect();
    // Recompute the residual from the forces so the two add up to the need exactly.
    let carried = contact_forces.iter().sum::<DVec3>();
    let carried_torque = contacts.iter().zip(&contact_forces).map(|(c, g)| (c.point - problem.reference).cross(*g)).sum::<DVec3>();
    WrenchSplit { residual_force: problem.force - carried, residual_torque: problem.torque - carried_torque, contact_forces }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standing(force: DVec3) -> SplitProblem {
        SplitProblem { force, torque: DVec3::ZERO, reference: DVec3::new(0.0, 1.0, 0.0), normal: DVec3::Y, friction: 1.0, weight: 686.7, height: 1.7 }
    }

    #[test]
    fn two_feet_carry_the_weight_without_residual() {
        let feet = [ContactPoint { body: 1, point: DVec3::new(-0.1, 0.0, 0.0) }, ContactPoint { body: 2, point: DVec3::new(0.1, 0.0, 0.0) }];
        let s = split_wrench(&standing(DVec3::new(0.0, 686.7, 0.0)), &feet);
        assert!(s.residual_force.length() < 1e-3 * 686.7, "{:?}", s.residual_force);
        assert!(s.residual_torque.length() < 1e-3 * 686.7, "{:?}", s.residual_torque);
        assert!((s.contact_forces[0].y - s.contact_forces[1].y).abs() < 1.0, "{:?}", s.contact_forces);
    }

    #[test]
    fn the_ground_cannot_pull_nor_push_beyond_friction() {
        let foot = [ContactPoint { body: 1, point: DVec3::ZERO }];
        // Asking for a downward pull: the ground gives nothing, the residual takes it all.
        let s = split_wrench(&standing(DVec3::new(0.0, -100.0, 0.0)), &foot);
        assert!(s.contact_forces[0].length() < 1.0, "{:?}", s.contact_forces);
        // Sideways twice the normal force with μ = 1: the cone caps the tangential part.
        let s = split_wrench(&SplitProblem { reference: DVec3::ZERO, ..standing(DVec3::new(200.0, 100.0, 0.0)) }, &foot);
        let g = s.contact_forces[0];
        assert!(g.x <= g.y * 1.0 + 1.0, "{g:?}");
        assert!(s.residual_force.x > 50.0, "{:?}", s.residual_force);
    }

    #[test]
    fn contacts_share_a_sideways_need_in_proportion_to_their_load() {
        // Two feet of two contacts each; the torque balance puts three times the load on the
        // foot under x = -0.1 as on the one under x = 0.3. A sideways need along x is free to go
        // to either foot (it makes no torque about the ground-level reference): each foot gets
        // its load's share, not half.
        let at = |body, x: f64, z: f64| ContactPoint { body, point: DVec3::new(x, 0.0, z) };
        let feet = [at(1, -0.1, -0.05), at(1, -0.1, 0.05), at(2, 0.3, -0.05), at(2, 0.3, 0.05)];
        let problem = SplitProblem { reference: DVec3::ZERO, ..standing(DVec3::new(100.0, 686.7, 0.0)) };
        let s = split_wrench(&problem, &feet);
        // The lean term costs a little residual (measured 1.0 N, 0.14 % of the weight).
        assert!(s.residual_force.length() < 5e-3 * 686.7 && s.residual_torque.length() < 5e-3 * 686.7, "{s:?}");
        let foot = |b: usize| s.contact_forces.iter().zip(&feet).filter(|(_, c)| c.body == b).map(|(g, _)| *g).sum::<DVec3>();
        let (heavy, light) = (foot(1), foot(2));
        assert!((heavy.y / light.y - 3.0).abs() < 0.05, "loads {heavy} {light}");
        assert!((heavy.x / light.x - 3.0).abs() < 0.15, "sideways {heavy} {light}: not in proportion to the load");
    }

    #[test]
    fn no_contact_leaves_everything_to_the_root() {
        let p = standing(DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(split_wrench(&p, &[]), WrenchSplit::all_residual(&p, 0));
    }
}
