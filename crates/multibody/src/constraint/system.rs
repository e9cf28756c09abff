//! [`ConstrainedSystem`]: a tree plus welds as an [`OdeSystem`] on `y = [q; v]`, with KKT forward
//! dynamics, Baumgarte terms and manifold projection (see the module docs of `constraint`).

use super::linalg::{
    cholesky_semidefinite_in_place, cholesky_solve_in_place, gram_in_place, TreeFactor,
};
use super::weld::Weld;
use crate::configuration;
use crate::crba::crba;
use crate::integrator::{LinearlyImplicit, OdeSystem};
use crate::jacobian::Jacobian;
use crate::joint::JointModel;
use crate::kinematics::{forward_kinematics, joint_motion};
use crate::model::Model;
use crate::rnea::rnea;
use crate::spatial::{SpatialForce, SpatialMotion};
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};

/// Relative pivot threshold below which a constraint row counts as dependent on the others.
/// Redundant rows of a 6D weld on a planar loop are exact zeros; 1e-12 of the largest pivot separates
/// them from genuinely weak rows by many orders of magnitude.
const REL_PIVOT_TOL: f64 = 1e-12;

/// Applied generalised forces, evaluated at every derivative call.
pub trait Forcing {
    /// Adds joint torques to `tau` and external wrenches to `f_ext` (both zeroed on entry). `f_ext[i]`
    /// acts on body `i`, in body `i`'s frame, about its origin (`f_ext[0]` is ignored). `ws` holds the
    /// placements and body velocities at `(q, v)`.
    #[allow(clippy::too_many_arguments)]
    fn apply(
        &mut self,
        t: f64,
        model: &Model,
        ws: &Workspace,
        q: &DVector<f64>,
        v: &DVector<f64>,
        tau: &mut DVector<f64>,
        f_ext: &mut [SpatialForce],
    );

    /// Adds the damping matrix `D = -d tau / d v` of the applied joint torques at `(q, v)` to `d`
    /// (nv x nv, zeroed on entry) and returns `true`, or returns `false` when there is no damping
    /// worth treating implicitly (the default). `D` must be symmetric positive semidefinite with
    /// nonzero entries only between velocity coordinates of the same joint, so that `M + g h D`
    /// keeps the tree sparsity of `M`. Used by the linearly implicit integrator
    /// ([`crate::integrator::Ros2`]); any approximation keeps its order 2.
    fn damping(
        &mut self,
        _model: &Model,
        _q: &DVector<f64>,
        _v: &DVector<f64>,
        _d: &mut DMatrix<f64>,
    ) -> bool {
        false
    }
}

/// No applied forces (gravity, if any, is the model's).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoForcing;

impl Forcing for NoForcing {
    fn apply(
        &mut self,
        _t: f64,
        _model: &Model,
        _ws: &Workspace,
        _q: &DVector<f64>,
        _v: &DVector<f64>,
        _tau: &mut DVector<f64>,
        _f_ext: &mut [SpatialForce],
    ) {
    }
}

/// Baumgarte stabilisation gains: `J qdd = -Jdot v - 2 alpha J v - beta^2 phi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Baumgarte {
    /// Velocity gain (1/s), >= 0.
    pub alpha: f64,
    /// Position gain (1/s), >= 0.
    pub beta: f64,
}

impl Baumgarte {
    /// No stabilisation (the exact index-1 equations).
    pub const OFF: Baumgarte = Baumgarte {
        alpha: 0.0,
        beta: 0.0,
    };
}

/// Projection onto the constraint manifold after each accepted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Whether to project at all.
    pub enabled: bool,
    /// Gauss-Newton stops when every residual entry is below this (m or rad).
    pub tol_position: f64,
    /// Gauss-Newton iteration budget.
    pub max_iterations: usize,
    /// The projection reports the state as changed (so the integrator re-evaluates the derivative
    /// there instead of reusing its last stage) only when some component moved by more than this
    /// (SI state units). A stage evaluated `d` away from the projected state perturbs the next step
    /// by about `h L d` (`L` the Lipschitz constant, `h L` < 3.3 for a stable DOPRI5 step), so a
    /// threshold far below the integrator's absolute tolerance changes nothing measurable.
    pub reevaluate_above: f64,
}

impl Default for Projection {
    /// Enabled, 1e-12 m / rad, 10 iterations (Gauss-Newton converges quadratically from the ~1e-9
    /// drift of one step, so 1-2 iterations suffice).
    fn default() -> Self {
        Self {
            enabled: true,
            tol_position: 1e-12,
            max_iterations: 10,
            reevaluate_above: 1e-13,
        }
    }
}

/// Errors of the constrained system.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConstraintError {
    /// A weld names a frame the model does not have.
    #[error("weld `{weld}`: frame index {frame} out of range (model has {n_frames} frames)")]
    UnknownFrame {
        /// Weld name.
        weld: String,
        /// Offending index.
        frame: usize,
        /// Number of model frames.
        n_frames: usize,
    },
    /// A weld holds a frame to another frame of the same body.
    #[error("weld `{weld}`: both frames are on body {body}, the weld would be void")]
    SameBody {
        /// Weld name.
        weld: String,
        /// Body index.
        body: usize,
    },
    /// The joint-space inertia matrix is not positive definite (a massless chain end?).
    #[error("mass matrix not positive definite at pivot {pivot} (coordinate `{coordinate}`)")]
    MassMatrix {
        /// Failing pivot.
        pivot: usize,
        /// Name of the velocity coordinate there.
        coordinate: String,
    },
    /// Gauss-Newton did not bring the closure error below the tolerance.
    #[error("projection onto the constraints did not converge: residual {residual} after {iterations} iterations")]
    Projection {
        /// Largest residual entry left (m or rad).
        residual: f64,
        /// Iterations done.
        iterations: usize,
    },
    /// A gain or tolerance is out of range.
    #[error("constraint setting `{name}` = {value}: {problem}")]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
}

/// Counters of the projections done by a [`ConstrainedSystem`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ProjectionStats {
    /// Projections done.
    pub projections: usize,
    /// Of which reused the factorisation of the derivative just evaluated at the same state
    /// (DOPRI5's last stage is its accepted state).
    pub reused_factorisation: usize,
    /// Gauss-Newton iterations in total.
    pub gauss_newton_iterations: usize,
    /// Projections that moved the state by more than [`Projection::reevaluate_above`].
    pub reevaluations: usize,
}

/// Closure error of the welds at one configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosureError {
    /// Largest position error (m).
    pub position: f64,
    /// Largest rotation error (rad).
    pub rotation: f64,
}

/// A tree closed by welds, as an ODE on `y = [q; v]`.
pub struct ConstrainedSystem<'m, F: Forcing> {
    model: &'m Model,
    welds: Vec<Weld>,
    /// Applied forces.
    pub forcing: F,
    /// Baumgarte gains.
    pub baumgarte: Baumgarte,
    /// Projection settings.
    pub projection: Projection,
    /// Kinematics/dynamics scratch (placements and velocities of the last evaluation).
    pub ws: Workspace,
    q: DVector<f64>,
    q_tmp: DVector<f64>,
    v: DVector<f64>,
    dq: DVector<f64>,
    zero_a: DVector<f64>,
    tau: DVector<f64>,
    rhs: DVector<f64>,
    qdd: DVector<f64>,
    f_ext: Vec<SpatialForce>,
    f_acc: Vec<SpatialForce>,
    bias_acc: Vec<SpatialMotion>,
    tree: TreeFactor,
    u_tree: DVector<f64>,
    x_model: DVector<f64>,
    jt: DMatrix<f64>,
    frame_jac: Jacobian,
    phi: DVector<f64>,
    jdot_v: DVector<f64>,
    gamma: DVector<f64>,
    /// `W = L^-T J^T` (tree order, nv x n_c): `S = W^T W`, `M^-1 J^T = L^-1 W`.
    w_mat: DMatrix<f64>,
    s_mat: DMatrix<f64>,
    lambda: DVector<f64>,
    active: Vec<bool>,
    error: Option<ConstraintError>,
    /// `[q; v]` at which `jt`, `phi`, the mass factor, `w_mat` and `s_mat` were last computed by
    /// [`Self::evaluate`], if still valid.
    cache: Vec<f64>,
    cache_t: f64,
    cache_valid: bool,
    /// `q` at which `ws.mass_matrix`, the tree factor, `jt`, `w_mat` and `s_mat` hold, if valid.
    factor_q: Vec<f64>,
    factor_valid: bool,
    /// Scratch of the Gauss-Newton projection (kept apart from the cached factors).
    s_gn: DMatrix<f64>,
    active_gn: Vec<bool>,
    mu: DVector<f64>,
    y_before: Vec<f64>,
    /// Projection counters.
    pub projection_stats: ProjectionStats,
    /// Reuse factorisations and evaluations at an unchanged `q` / `(t, y)` (on by default; off
    /// only to check that the caches change nothing).
    pub caching: bool,
    /// Stage-equation data of the linearly implicit integrator (see [`LinearlyImplicit`]).
    implicit: ImplicitData,
    /// How many further steps [`LinearlyImplicit::prepare`] may keep the stage-equation
    /// operator of an earlier step (its mass matrix, constraint rows, damping and the
    /// factorisation of `M + g h D`) while `g h` is unchanged, instead of forming it again at the
    /// step's state (0, the default: every step). A Rosenbrock-W method keeps its order with any
    /// operator; an operator a few steps old only shifts the damping it treats implicitly by the
    /// change of `M`, `J` and `D` over those steps. "Unchanged" is within 1 %: steps landing on
    /// output times differ from each other in the last bits.
    pub implicit_reuse: usize,
}

/// What [`ConstrainedSystem::prepare`] keeps for the stage solves of one ROS2 step: the mass
/// matrix, constraint rows and normal-space operator at the step's start, the damping matrix and
/// the factorisation of `M + g h D` with its constraint space.
struct ImplicitData {
    gamma_h: f64,
    /// Steps the operator has been reused for; `None` before the first [`LinearlyImplicit::prepare`].
    age: Option<usize>,
    has_damping: bool,
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    m_gamma: DMatrix<f64>,
    tree_gamma: TreeFactor,
    jt: DMatrix<f64>,
    /// `W = L^-T J^T` and the factor of `M` at the step's start (`M^-1 J^T = L^-1 W`).
    w_mat: DMatrix<f64>,
    tree: TreeFactor,
    s_factor: DMatrix<f64>,
    active: Vec<bool>,
    w_gamma: DMatrix<f64>,
    s_gamma: DMatrix<f64>,
    active_gamma: Vec<bool>,
    lam: DVector<f64>,
    k_n: DVector<f64>,
    b: DVector<f64>,
    u: DVector<f64>,
    x: DVector<f64>,
    r_v: DVector<f64>,
}

impl<'m, F: Forcing> ConstrainedSystem<'m, F> {
    /// A system of `model` closed by `welds` under `forcing`, with Baumgarte off and projection on.
    pub fn new(model: &'m Model, welds: Vec<Weld>, forcing: F) -> Result<Self, ConstraintError> {
        let n_frames = model.frames.len();
        for w in &welds {
            let frames = match &w.target {
                super::WeldTarget::World(_) => vec![w.frame],
                super::WeldTarget::Frame { frame, .. } => vec![w.frame, *frame],
            };
            for &f in &frames {
                if f >= n_frames {
                    return Err(ConstraintError::UnknownFrame {
                        weld: w.name.clone(),
                        frame: f,
                        n_frames,
                    });
                }
            }
            if let Some(b2) = w.body2(model) {
                if b2 == model.frames[w.frame].body {
                    return Err(ConstraintError::SameBody {
                        weld: w.name.clone(),
                        body: b2,
                    });
                }
            }
        }
        let (nq, nv, nc, nb) = (model.nq, model.nv, 6 * welds.len(), model.n_bodies());
        Ok(Self {
            model,
            welds,
            forcing,
            baumgarte: Baumgarte::OFF,
            projection: Projection::default(),
            ws: Workspace::new(model),
            q: DVector::zeros(nq),
            q_tmp: DVector::zeros(nq),
            v: DVector::zeros(nv),
            dq: DVector::zeros(nv),
            zero_a: DVector::zeros(nv),
            tau: DVector::zeros(nv),
            rhs: DVector::zeros(nv),
            qdd: DVector::zeros(nv),
            f_ext: vec![SpatialForce::zero(); nb],
            f_acc: vec![SpatialForce::zero(); nb],
            bias_acc: vec![SpatialMotion::zero(); nb],
            tree: TreeFactor::new(model),
            u_tree: DVector::zeros(nv),
            x_model: DVector::zeros(nv),
            jt: DMatrix::zeros(nv, nc),
            frame_jac: Jacobian::zeros(nv),
            phi: DVector::zeros(nc),
            jdot_v: DVector::zeros(nc),
            gamma: DVector::zeros(nc),
            w_mat: DMatrix::zeros(nv, nc),
            s_mat: DMatrix::zeros(nc, nc),
            lambda: DVector::zeros(nc),
            active: vec![true; nc],
            error: None,
            cache: vec![0.0; nq + nv],
            cache_t: f64::NAN,
            cache_valid: false,
            factor_q: vec![0.0; nq],
            factor_valid: false,
            s_gn: DMatrix::zeros(nc, nc),
            active_gn: vec![true; nc],
            mu: DVector::zeros(nc),
            y_before: vec![0.0; nq + nv],
            projection_stats: ProjectionStats::default(),
            caching: true,
            implicit_reuse: 0,
            implicit: ImplicitData {
                gamma_h: 0.0,
                age: None,
                has_damping: false,
                mass: DMatrix::zeros(nv, nv),
                damping: DMatrix::zeros(nv, nv),
                m_gamma: DMatrix::zeros(nv, nv),
                tree_gamma: TreeFactor::new(model),
                jt: DMatrix::zeros(nv, nc),
                w_mat: DMatrix::zeros(nv, nc),
                tree: TreeFactor::new(model),
                s_factor: DMatrix::zeros(nc, nc),
                active: vec![true; nc],
                w_gamma: DMatrix::zeros(nv, nc),
                s_gamma: DMatrix::zeros(nc, nc),
                active_gamma: vec![true; nc],
                lam: DVector::zeros(nc),
                k_n: DVector::zeros(nv),
                b: DVector::zeros(nv),
                u: DVector::zeros(nv),
                x: DVector::zeros(nv),
                r_v: DVector::zeros(nv),
            },
        })
    }

    /// Sets the Baumgarte gains.
    pub fn set_baumgarte(&mut self, b: Baumgarte) -> Result<(), ConstraintError> {
        for (name, value) in [("baumgarte.alpha", b.alpha), ("baumgarte.beta", b.beta)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ConstraintError::BadSetting {
                    name,
                    value,
                    problem: "must be finite and >= 0",
                });
            }
        }
        self.baumgarte = b;
        Ok(())
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// The welds, in row order (weld `k` owns rows `6k..6k + 6`).
    pub fn welds(&self) -> &[Weld] {
        &self.welds
    }

    /// Number of constraint rows.
    pub fn nc(&self) -> usize {
        6 * self.welds.len()
    }

    /// `y = [q; v]`.
    pub fn state(&self, q: &DVector<f64>, v: &DVector<f64>) -> Vec<f64> {
        q.iter().chain(v.iter()).copied().collect()
    }

    /// The first error met inside a derivative or projection call (the integrator then sees NaN).
    pub fn take_error(&mut self) -> Option<ConstraintError> {
        self.error.take()
    }

    /// Joint accelerations of the last [`Self::evaluate`].
    pub fn qdd(&self) -> &DVector<f64> {
        &self.qdd
    }

    /// Wrench of weld `k` on frame 1's body from the last [`Self::evaluate`]: moment about the frame-1
    /// origin and force, world axes (N m, N). The target body receives the opposite.
    pub fn weld_wrench(&self, k: usize) -> SpatialForce {
        let l = &self.lambda;
        SpatialForce::new(
            nalgebra::Vector3::new(l[6 * k], l[6 * k + 1], l[6 * k + 2]),
            nalgebra::Vector3::new(l[6 * k + 3], l[6 * k + 4], l[6 * k + 5]),
        )
    }

    /// Applied joint torques of the last [`Self::evaluate`] (forcing only, no constraint forces).
    pub fn applied_tau(&self) -> &DVector<f64> {
        &self.tau
    }

    fn load(&mut self, y: &[f64]) {
        let (nq, nv) = (self.model.nq, self.model.nv);
        self.q.as_mut_slice().copy_from_slice(&y[..nq]);
        self.v.as_mut_slice().copy_from_slice(&y[nq..nq + nv]);
    }

    /// Constrained forward dynamics at `(t, y)`: fills `qdd` and the multipliers.
    pub fn evaluate(&mut self, t: f64, y: &[f64]) -> Result<(), ConstraintError> {
        let n = self.model.nq + self.model.nv;
        if self.caching && self.cache_valid && self.cache_t == t && self.cache.as_slice() == &y[..n]
        {
            // Same state as the last evaluation (an output sample followed by the next step).
            return Ok(());
        }
        self.cache_valid = false;
        self.load(y);
        let model = self.model;
        // RNEA with zero acceleration gives the bias h = C v + g and, on the way, the placements and
        // body velocities the forcing and the constraint rows read: one kinematics pass for all.
        let h = rnea(model, &mut self.ws, &self.q, &self.v, &self.zero_a, None);
        self.rhs.copy_from(h);
        self.rhs.neg_mut();
        self.tau.fill(0.0);
        for f in self.f_ext.iter_mut() {
            *f = SpatialForce::zero();
        }
        self.forcing.apply(
            t,
            model,
            &self.ws,
            &self.q,
            &self.v,
            &mut self.tau,
            &mut self.f_ext,
        );
        // rhs = tau + sum_i J_i^T f_ext_i - h.
        self.rhs += &self.tau;
        self.add_external_forces();
        self.constraint_rows(true);
        self.ensure_factors()?;
        self.tree.solve_in_place(self.rhs.as_mut_slice());
        self.qdd.copy_from(&self.rhs);
        let nc = self.nc();
        if nc > 0 {
            let (a, b) = (self.baumgarte.alpha, self.baumgarte.beta);
            for c in 0..nc {
                let jv = self.jt.column(c).dot(&self.v);
                self.gamma[c] = -self.jdot_v[c]
                    - 2.0 * a * jv
                    - b * b * self.phi[c]
                    - self.jt.column(c).dot(&self.qdd);
            }
            self.lambda.copy_from(&self.gamma);
            cholesky_solve_in_place(&self.s_mat, Some(&self.active), self.lambda.as_mut_slice());
            self.constraint_response();
            self.qdd += &self.x_model;
        }
        self.cache.copy_from_slice(&y[..n]);
        self.cache_t = t;
        self.cache_valid = true;
        Ok(())
    }

    /// Adds the generalised forces `sum_i J_i^T f_ext_i` of the external wrenches to `rhs`: the
    /// backward pass of RNEA alone (Featherstone 2008, Table 5.1, second loop).
    fn add_external_forces(&mut self) {
        let model = self.model;
        if self
            .f_ext
            .iter()
            .skip(1)
            .all(|f| *f == SpatialForce::zero())
        {
            return;
        }
        self.f_acc.copy_from_slice(&self.f_ext);
        for i in (1..model.n_bodies()).rev() {
            let b = &model.bodies[i];
            let fi = self.f_acc[i];
            let fv = fi.to_vector();
            let s = &self.ws.motion_subspace[i];
            for k in 0..b.joint.nv() {
                self.rhs[b.idx_v + k] += s.column(k).dot(&fv);
            }
            if b.parent != 0 {
                let fp = self.ws.parent_from_body[i].act_force(&fi);
                self.f_acc[b.parent] += fp;
            }
        }
    }

    /// `phi`, `J^T` (and, with `with_bias`, `Jdot v`) from the placements and velocities in `ws`.
    fn constraint_rows(&mut self, with_bias: bool) {
        let model = self.model;
        if with_bias {
            self.bias_acc[0] = SpatialMotion::zero();
            for i in 1..model.n_bodies() {
                let p = model.bodies[i].parent;
                let vj = joint_motion(model, &self.ws, i, self.v.as_slice());
                self.bias_acc[i] = self.ws.parent_from_body[i].inv_act_motion(&self.bias_acc[p])
                    + self.ws.velocity[i].cross_motion(&vj);
            }
        }
        for (k, w) in self.welds.iter().enumerate() {
            w.residual(
                model,
                &self.ws,
                &mut self.phi.as_mut_slice()[6 * k..6 * k + 6],
            );
            w.jacobian_transposed(model, &self.ws, &mut self.frame_jac, &mut self.jt, 6 * k);
            if with_bias {
                w.jdot_v(
                    model,
                    &self.ws,
                    &self.bias_acc,
                    &mut self.jdot_v.as_mut_slice()[6 * k..6 * k + 6],
                );
            }
        }
    }

    /// `M`, its factor and (with welds) `W`, `S` at `self.q`, unless already there (they depend on
    /// `q` only; `jt` must hold the rows at `self.q`).
    fn ensure_factors(&mut self) -> Result<(), ConstraintError> {
        if self.caching && self.factor_valid && self.factor_q.as_slice() == self.q.as_slice() {
            return Ok(());
        }
        self.factor_valid = false;
        self.factor_mass()?;
        if self.nc() > 0 {
            self.factor_constraint_space();
        }
        self.factor_q.copy_from_slice(self.q.as_slice());
        self.factor_valid = true;
        Ok(())
    }

    /// `M(q) = L^T L` (tree-sparse) for the `q` in `self.q`.
    fn factor_mass(&mut self) -> Result<(), ConstraintError> {
        crba(self.model, &mut self.ws, &self.q);
        self.tree
            .factor(&self.ws.mass_matrix)
            .map_err(|pivot| ConstraintError::MassMatrix {
                pivot,
                coordinate: self.model.v_names.get(pivot).cloned().unwrap_or_default(),
            })
    }

    /// `W = L^-T J^T` and `S = W^T W = J M^-1 J^T`, factored semidefinitely (needs the mass factor and
    /// `jt`).
    fn factor_constraint_space(&mut self) {
        self.tree.solve_lt_columns(&self.jt, &mut self.w_mat);
        gram_in_place(&self.w_mat, &mut self.s_mat);
        cholesky_semidefinite_in_place(&mut self.s_mat, REL_PIVOT_TOL, &mut self.active);
    }

    /// `x_model = M^-1 J^T lambda = L^-1 (W lambda)`.
    fn constraint_response(&mut self) {
        self.u_tree.gemv(1.0, &self.w_mat, &self.lambda, 0.0);
        self.tree
            .solve_l(self.u_tree.as_mut_slice(), self.x_model.as_mut_slice());
    }

    /// `v <- v - M^-1 J^T S^-1 J v`: the M-orthogonal projection onto `J v = 0`, with the cached
    /// factors at `self.q`.
    fn velocity_projection(&mut self) {
        self.mu.gemv_tr(1.0, &self.jt, &self.v, 0.0);
        cholesky_solve_in_place(&self.s_mat, Some(&self.active), self.mu.as_mut_slice());
        self.u_tree.gemv(1.0, &self.w_mat, &self.mu, 0.0);
        self.tree
            .solve_l(self.u_tree.as_mut_slice(), self.x_model.as_mut_slice());
        self.v -= &self.x_model;
    }

    /// Closure error of the welds at configuration `q`.
    pub fn closure_error(&mut self, q: &[f64]) -> ClosureError {
        self.cache_valid = false;
        self.q.as_mut_slice().copy_from_slice(q);
        forward_kinematics(self.model, &mut self.ws, &self.q);
        let mut e = ClosureError::default();
        let mut r = [0.0; 6];
        for w in &self.welds {
            w.residual(self.model, &self.ws, &mut r);
            e.rotation = e
                .rotation
                .max((r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt());
            e.position = e
                .position
                .max((r[3] * r[3] + r[4] * r[4] + r[5] * r[5]).sqrt());
        }
        e
    }

    /// Kinetic energy `v^T M v / 2` (J) at `y`.
    pub fn kinetic_energy(&mut self, y: &[f64]) -> f64 {
        self.cache_valid = false;
        self.factor_valid = false;
        self.load(y);
        let m = crba(self.model, &mut self.ws, &self.q);
        0.5 * self.v.dot(&(m * &self.v))
    }

    /// Projects `y = [q; v]` onto the position and velocity constraint manifolds (and renormalises
    /// quaternions). Returns the Gauss-Newton iterations used.
    pub fn project_state(&mut self, y: &mut [f64]) -> Result<usize, ConstraintError> {
        let (nq, nv) = (self.model.nq, self.model.nv);
        // Reuse the factorisation of the last derivative evaluation when it was at this very state
        // and that state is already on the position manifold: then only the velocity projection
        // (a few triangular solves) is left.
        let hit = self.caching && self.cache_valid && self.cache.as_slice() == &y[..nq + nv];
        self.projection_stats.projections += 1;
        self.load(y);
        let model = self.model;
        configuration::normalize(model, &mut self.q);
        let mut iterations = 0;
        // The multipliers and accelerations of the cached evaluation stay untouched: the
        // projection works in `mu`, `s_gn` and `x_model`.
        let factors_at_y = self.factor_valid && self.factor_q.as_slice() == &y[..nq];
        if hit && factors_at_y && self.phi.amax() < self.projection.tol_position {
            self.projection_stats.reused_factorisation += 1;
            self.velocity_projection();
        } else if self.nc() > 0 {
            self.cache_valid = false;
            loop {
                forward_kinematics(model, &mut self.ws, &self.q);
                self.constraint_rows(false);
                let residual = self.phi.amax();
                if residual < self.projection.tol_position {
                    break;
                }
                if iterations == self.projection.max_iterations {
                    return Err(ConstraintError::Projection {
                        residual,
                        iterations,
                    });
                }
                // Minimum-norm Gauss-Newton step: dq = -J^T (J J^T)^-1 phi.
                gram_in_place(&self.jt, &mut self.s_gn);
                cholesky_semidefinite_in_place(&mut self.s_gn, REL_PIVOT_TOL, &mut self.active_gn);
                self.mu.copy_from(&self.phi);
                cholesky_solve_in_place(&self.s_gn, Some(&self.active_gn), self.mu.as_mut_slice());
                self.dq.gemv(-1.0, &self.jt, &self.mu, 0.0);
                configuration::integrate(model, &self.q, &self.dq, 1.0, &mut self.q_tmp);
                std::mem::swap(&mut self.q, &mut self.q_tmp);
                iterations += 1;
            }
            // Velocity, with J and M at the projected q (kept for the next evaluation there).
            self.ensure_factors()?;
            self.velocity_projection();
        }
        self.projection_stats.gauss_newton_iterations += iterations;
        y[..nq].copy_from_slice(self.q.as_slice());
        y[nq..nq + nv].copy_from_slice(self.v.as_slice());
        Ok(iterations)
    }
}

/// `qdot` from `v` joint by joint (see the module docs of `constraint` for the conventions).
pub(crate) fn configuration_rate(model: &Model, q: &[f64], v: &[f64], qdot: &mut [f64]) {
    for b in &model.bodies[1..] {
        let (iq, iv) = (b.idx_q, b.idx_v);
        match b.joint {
            JointModel::Revolute { .. } => qdot[iq] = v[iv],
            JointModel::Spherical { .. } => {
                quat_rate(&q[iq..iq + 4], &v[iv..iv + 3], &mut qdot[iq..iq + 4])
            }
            JointModel::Free => {
                let r = crate::joint::quat_to_matrix(&q[iq + 3..iq + 7]);
                let lin = r * nalgebra::Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]);
                qdot[iq..iq + 3].copy_from_slice(lin.as_slice());
                quat_rate(
                    &q[iq + 3..iq + 7],
                    &v[iv..iv + 3],
                    &mut qdot[iq + 3..iq + 7],
                );
            }
        }
    }
}

/// `d/dt q = q (x) (0, omega) / 2` for `q` stored `(x, y, z, w)` and `omega` in child axes.
fn quat_rate(q: &[f64], w: &[f64], out: &mut [f64]) {
    let (x, y, z, s) = (q[0], q[1], q[2], q[3]);
    out[0] = 0.5 * (s * w[0] + y * w[2] - z * w[1]);
    out[1] = 0.5 * (s * w[1] + z * w[0] - x * w[2]);
    out[2] = 0.5 * (s * w[2] + x * w[1] - y * w[0]);
    out[3] = -0.5 * (x * w[0] + y * w[1] + z * w[2]);
}

impl<F: Forcing> OdeSystem for ConstrainedSystem<'_, F> {
    fn dim(&self) -> usize {
        self.model.nq + self.model.nv
    }

    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let (nq, nv) = (self.model.nq, self.model.nv);
        match self.evaluate(t, y) {
            Ok(()) => {
                configuration_rate(self.model, &y[..nq], &y[nq..], &mut dydt[..nq]);
                dydt[nq..nq + nv].copy_from_slice(self.qdd.as_slice());
            }
            Err(e) => {
                self.error.get_or_insert(e);
                dydt.fill(f64::NAN);
            }
        }
    }

    fn project(&mut self, _t: f64, y: &mut [f64]) -> bool {
        if !self.projection.enabled {
            // Quaternions are still renormalised: that projection is always consistent.
            self.load(y);
            configuration::normalize(self.model, &mut self.q);
            y[..self.model.nq].copy_from_slice(self.q.as_slice());
            return true;
        }
        let n = y.len();
        self.y_before[..n].copy_from_slice(y);
        if let Err(e) = self.project_state(y) {
            self.error.get_or_insert(e);
            y.fill(f64::NAN);
            return true;
        }
        let moved = self.y_before[..n]
            .iter()
            .zip(y.iter())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let changed = moved > self.projection.reevaluate_above;
        if changed {
            self.projection_stats.reevaluations += 1;
        }
        changed
    }
}

/// The stage equations `(I - g h A) k = r` of ROS2 with `A` the exact Jacobian of the constrained
/// accelerations with respect to `v` through the joint damping, `-G D` (`G = M^-1 - M^-1 J^T S^-1 J
/// M^-1` the constrained inverse inertia; no `q` rows or columns).
///
/// Splitting `k_v = k_n + k_t` into the part normal to the constraints, `k_n = M^-1 J^T S^-1 J r_v`
/// (which `G D` cannot change, since `J G = 0`), and a tangent part, the tangent part solves the
/// KKT system `[(M + g h D), J^T; J, 0] [k_t; -mu] = [M r_v - g h D k_n; 0]`: a constrained
/// forward-dynamics solve with the mass matrix `M + g h D`, which keeps the tree sparsity of `M`.
/// The configuration part is `k_q = r_q`.
impl<F: Forcing> LinearlyImplicit for ConstrainedSystem<'_, F> {
    fn prepare(&mut self, t: f64, y: &[f64], gamma_h: f64) {
        if let Some(age) = self.implicit.age {
            // Steps that land on output times differ from the controller's step in the last
            // bits: an operator made at a step within 1 % is kept (as the operator of a slightly
            // different `A`, which a W-method allows).
            let same_step = (gamma_h - self.implicit.gamma_h).abs() <= 0.01 * gamma_h;
            if self.caching && age < self.implicit_reuse && same_step {
                self.implicit.age = Some(age + 1);
                return;
            }
        }
        self.implicit.age = Some(0);
        // The derivative at (t, y) was just evaluated: M, J^T, W and S are there (else evaluate).
        if let Err(e) = self.evaluate(t, y) {
            self.error.get_or_insert(e);
        }
        self.load(y);
        let model = self.model;
        let nc = self.nc();
        let im = &mut self.implicit;
        im.gamma_h = gamma_h;
        im.mass.copy_from(&self.ws.mass_matrix);
        im.damping.fill(0.0);
        im.has_damping = self
            .forcing
            .damping(model, &self.q, &self.v, &mut im.damping);
        if nc > 0 {
            im.jt.copy_from(&self.jt);
            im.s_factor.copy_from(&self.s_mat);
            im.active.copy_from_slice(&self.active);
            // M^-1 J^T = L^-1 W: keep W and the factor of M, one solve per stage instead of n_c.
            im.w_mat.copy_from(&self.w_mat);
            im.tree.clone_from(&self.tree);
        }
        im.m_gamma.copy_from(&im.mass);
        if im.has_damping {
            im.m_gamma += &im.damping * gamma_h;
        }
        if let Err(pivot) = im.tree_gamma.factor(&im.m_gamma) {
            self.error.get_or_insert(ConstraintError::MassMatrix {
                pivot,
                coordinate: model.v_names.get(pivot).cloned().unwrap_or_default(),
            });
        }
        if nc > 0 {
            im.tree_gamma.solve_lt_columns(&im.jt, &mut im.w_gamma);
            gram_in_place(&im.w_gamma, &mut im.s_gamma);
            cholesky_semidefinite_in_place(&mut im.s_gamma, REL_PIVOT_TOL, &mut im.active_gamma);
        }
    }

    fn solve(&mut self, r: &mut [f64]) {
        let nq = self.model.nq;
        let nc = self.nc();
        let im = &mut self.implicit;
        let r_v = &mut r[nq..];
        im.r_v.as_mut_slice().copy_from_slice(r_v);
        let r_vec = &im.r_v;
        // Normal part: k_n = M^-1 J^T S^-1 J r_v.
        if nc > 0 {
            im.lam.gemv_tr(1.0, &im.jt, r_vec, 0.0);
            cholesky_solve_in_place(&im.s_factor, Some(&im.active), im.lam.as_mut_slice());
            im.u.gemv(1.0, &im.w_mat, &im.lam, 0.0);
            im.tree.solve_l(im.u.as_mut_slice(), im.k_n.as_mut_slice());
        } else {
            im.k_n.fill(0.0);
        }
        // Tangent part: KKT with M + g h D and right-hand side M r_v - g h D k_n.
        im.b.gemv(1.0, &im.mass, r_vec, 0.0);
        if im.has_damping {
            im.b.gemv(-im.gamma_h, &im.damping, &im.k_n, 1.0);
        }
        im.tree_gamma.solve_in_place(im.b.as_mut_slice());
        if nc > 0 {
            im.lam.gemv_tr(1.0, &im.jt, &im.b, 0.0);
            cholesky_solve_in_place(&im.s_gamma, Some(&im.active_gamma), im.lam.as_mut_slice());
            im.u.gemv(1.0, &im.w_gamma, &im.lam, 0.0);
            im.tree_gamma
                .solve_l(im.u.as_mut_slice(), im.x.as_mut_slice());
            im.b -= &im.x;
        }
        for (i, out) in r_v.iter_mut().enumerate() {
            *out = im.b[i] + im.k_n[i];
        }
    }
}
