//! The inverse-dynamics solver: RNEA with palm loads on the tree rooted at the left ankle, plus the
//! minimum stiffness-weighted resolution of the right-boot reaction (see the crate docs).

use crate::{IdError, Motion};
use astronaut::{Astronaut, BallJoints};
use multibody::jacobian::{frame_jacobian, Jacobian};
use multibody::kinematics::frame_placement;
use multibody::rnea::rnea;
use multibody::{SpatialForce, Workspace};
use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

/// What the pass solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Both boots clamped, palm loads applied, the leg loop resolved by minimum stiffness-weighted norm.
    Clamped,
    /// Plain RNEA of the tree rooted at the left ankle: no loop closure, no external loads.
    OpenTree,
}

/// Torques and boot reactions at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueSample {
    /// Time, s.
    pub t: f64,
    /// Joint torques per anatomical dof, N m.
    pub tau: DVector<f64>,
    /// Wrench of the foot restraint on the right boot, world axes, moment about the right ankle centre
    /// (zero in open-tree mode).
    pub right_boot: SpatialForce,
    /// Wrench of the foot restraint on the left boot (the tree root), world axes, moment about the left
    /// ankle centre (the world origin).
    pub left_boot: SpatialForce,
}

/// Torques over a motion.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueHistory {
    /// Dof names, the order of each `tau`.
    pub dof_names: Vec<String>,
    /// One per motion sample.
    pub samples: Vec<TorqueSample>,
}

/// Reusable solver state (model, workspace, buffers).
#[derive(Debug, Clone)]
pub struct InverseDynamics {
    /// The astronaut model used (Euler chain by default).
    pub astronaut: Astronaut,
    ws: Workspace,
    jac: Jacobian,
    fext: Vec<SpatialForce>,
    /// Weight `1 / k_j` per anatomical dof (rad / N m).
    pub weights: DVector<f64>,
}

/// Loop-resolution condition number beyond which the right-boot Jacobian counts as rank-deficient.
const MAX_LOOP_CONDITION: f64 = 1e12;

impl InverseDynamics {
    /// A solver for the scenario's astronaut, ball joints modelled as `balls` (the results are the same
    /// anatomical torques either way).
    pub fn new(scn: &scenario::Scenario, balls: BallJoints) -> Result<Self, IdError> {
        let astronaut = Astronaut::from_scenario(scn, balls, false)?;
        let ws = Workspace::new(&astronaut.model);
        let jac = Jacobian::zeros(astronaut.model.nv);
        let fext = vec![SpatialForce::zero(); astronaut.model.n_bodies()];
        let weights = DVector::from_iterator(
            astronaut.n_angles(),
            scn.astronaut
                .joints
                .iter()
                .flat_map(|j| std::iter::repeat_n(1.0 / j.stiffness, j.kind.n_dof())),
        );
        Ok(Self {
            astronaut,
            ws,
            jac,
            fext,
            weights,
        })
    }

    /// Anatomical generalised forces of the right-boot wrench: `tau = J_angᵀ W`, as a 6 x 31 Jacobian
    /// `J_ang` of the right boot with respect to the anatomical angle rates (world-aligned, ang:lin).
    fn right_boot_jacobian(
        a: &Astronaut,
        ws: &Workspace,
        jac: &mut Jacobian,
        angles: &DVector<f64>,
    ) -> DMatrix<f64> {
        let m = &a.model;
        frame_jacobian(m, ws, a.frames.right_boot, jac);
        let n = a.n_angles();
        let mut out = DMatrix::zeros(6, n);
        for k in 0..n {
            let mut e = DVector::zeros(n);
            e[k] = 1.0;
            let v = a.v_from_angle_rates(angles, &e);
            out.set_column(k, &(&*jac * v));
        }
        out
    }

    /// Torques at one instant. `palm_loads` = forces of the bar on the left and right palm (world, N),
    /// ignored in open-tree mode.
    pub fn solve(
        &mut self,
        t: f64,
        angles: &DVector<f64>,
        rates: &DVector<f64>,
        accels: &DVector<f64>,
        palm_loads: Option<&[Vector3<f64>; 2]>,
        mode: Mode,
    ) -> Result<TorqueSample, IdError> {
        let a = &self.astronaut;
        let m = &a.model;
        let q = a.q_from_angles(angles);
        let v = a.v_from_angle_rates(angles, rates);
        let acc = a.a_from_angle_accels(angles, rates, accels);
        for f in self.fext.iter_mut() {
            *f = SpatialForce::zero();
        }
        // Kinematics for the load points (rnea recomputes the same placements).
        multibody::kinematics::forward_kinematics(m, &mut self.ws, &q);
        if mode == Mode::Clamped {
            if let Some(loads) = palm_loads {
                for (frame, force) in [
                    (a.frames.left_palm, loads[0]),
                    (a.frames.right_palm, loads[1]),
                ] {
                    let body = m.frames[frame].body;
                    let p = frame_placement(m, &self.ws, frame).translation;
                    let f_world = SpatialForce::from_force_at_point(force, p);
                    self.fext[body] += self.ws.world_from_body[body].inv_act_force(&f_world);
                }
            }
        }
        let tau0 = a.angle_torques(
            angles,
            rnea(m, &mut self.ws, &q, &v, &acc, Some(&self.fext)),
        );
        let mut right = SpatialForce::zero();
        let tau = if mode == Mode::Clamped {
            // tau(W) = tau0 - Jᵀ W; minimise (tau0 - JᵀW)ᵀ K⁻¹ (tau0 - JᵀW):
            // (J K⁻¹ Jᵀ) W = J K⁻¹ tau0.
            let j = Self::right_boot_jacobian(a, &self.ws, &mut self.jac, angles);
            let jw = DMatrix::from_fn(6, j.ncols(), |r, c| j[(r, c)] * self.weights[c]);
            let lhs: Matrix6<f64> = Matrix6::from_fn(|r, c| jw.row(r).dot(&j.row(c)));
            let rhs: Vector6<f64> = Vector6::from_fn(|r, _| jw.row(r).dot(&tau0.transpose()));
            let svd = lhs.svd(false, false);
            let cond = svd.singular_values.max() / svd.singular_values.min();
            if !cond.is_finite() || cond > MAX_LOOP_CONDITION {
                return Err(IdError::SingularLoop { t });
            }
            let w = lhs
                .cholesky()
                .ok_or(IdError::SingularLoop { t })?
                .solve(&rhs);
            right = SpatialForce::from_vector(&w);
            // Add W as an external force on the right foot and rerun RNEA, so the root reaction below
            // includes it (tau equals tau0 - Jᵀ W to round-off).
            let frame = a.frames.right_boot;
            let body = m.frames[frame].body;
            let p = frame_placement(m, &self.ws, frame).translation;
            let w_origin = SpatialForce::new(right.angular + p.cross(&right.linear), right.linear);
            self.fext[body] += self.ws.world_from_body[body].inv_act_force(&w_origin);
            a.angle_torques(
                angles,
                rnea(m, &mut self.ws, &q, &v, &acc, Some(&self.fext)),
            )
        } else {
            tau0
        };
        Ok(TorqueSample {
            t,
            tau,
            right_boot: right,
            left_boot: self.ws.force[0],
        })
    }

    /// Torques over a whole motion.
    pub fn run(&mut self, motion: &Motion, mode: Mode) -> Result<TorqueHistory, IdError> {
        let mut samples = Vec::with_capacity(motion.t.len());
        for k in 0..motion.t.len() {
            let loads = motion.palm_loads.as_ref().map(|l| &l[k]);
            samples.push(self.solve(
                motion.t[k],
                &motion.angles[k],
                &motion.rates[k],
                &motion.accels[k],
                loads,
                mode,
            )?);
        }
        Ok(TorqueHistory {
            dof_names: self.astronaut.angle_names.clone(),
            samples,
        })
    }
}

impl TorqueHistory {
    /// CSV: `t`, `tau.<dof>` (N m) for every dof, then the right- and left-boot reaction wrenches
    /// `right_boot.mx, my, mz, fx, fy, fz`, `left_boot.*` (world axes; N m about each ankle centre, N).
    /// Shortest round-trip number formatting.
    pub fn write_csv(&self, out: impl std::io::Write) -> std::io::Result<()> {
        self.write_csv_with_parts(&[], out)
    }

    /// [`Self::write_csv`], then for each `(prefix, part)` of `parts` the columns `<prefix>.<dof>`
    /// (N m) of that history (`torques.csv`: `static` and `inertial`). Every part must have this
    /// history's sample times.
    pub fn write_csv_with_parts(
        &self,
        parts: &[(&str, &TorqueHistory)],
        out: impl std::io::Write,
    ) -> std::io::Result<()> {
        for (prefix, p) in parts {
            let same_times = p.samples.len() == self.samples.len()
                && p.samples.iter().zip(&self.samples).all(|(a, b)| a.t == b.t);
            if !same_times || p.dof_names != self.dof_names {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    format!(
                        "torque part `{prefix}`: not sampled like the total (times or dof differ)"
                    ),
                ));
            }
        }
        let mut header = vec!["t".to_string()];
        header.extend(self.dof_names.iter().map(|d| format!("tau.{d}")));
        for b in ["right_boot", "left_boot"] {
            for c in ["mx", "my", "mz", "fx", "fy", "fz"] {
                header.push(format!("{b}.{c}"));
            }
        }
        for (prefix, _) in parts {
            header.extend(self.dof_names.iter().map(|d| format!("{prefix}.{d}")));
        }
        let mut csv = csv::Writer::from_writer(out);
        csv.write_record(&header).map_err(std::io::Error::from)?;
        for (k, s) in self.samples.iter().enumerate() {
            let mut row = vec![format!("{:?}", s.t)];
            row.extend(s.tau.iter().map(|x| format!("{x:?}")));
            for w in [&s.right_boot, &s.left_boot] {
                row.extend(w.to_vector().iter().map(|x| format!("{x:?}")));
            }
            for (_, p) in parts {
                row.extend(p.samples[k].tau.iter().map(|x| format!("{x:?}")));
            }
            csv.write_record(&row).map_err(std::io::Error::from)?;
        }
        csv.flush()?;
        Ok(())
    }
}
