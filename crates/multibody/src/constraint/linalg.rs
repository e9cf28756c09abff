//! Dense in-place Cholesky factorisation and solves for the KKT system, without allocation.
//!
//! Matrices are `nalgebra::DMatrix` (column-major) used as plain storage; only the lower triangle is
//! read and written. The semidefinite variant drops pivots that fall below a relative threshold, which
//! is how redundant constraint rows (a 6D weld closing a planar loop, say) are handled: their
//! multipliers are set to zero and the remaining rows are solved exactly.

// Index loops are the textbook form of these factorisations and keep the access pattern explicit.
#![allow(clippy::needless_range_loop)]

use crate::model::Model;
use nalgebra::DMatrix;

/// Marks "no parent" in [`TreeFactor`]'s dof-parent array.
const NONE: usize = usize::MAX;

/// `M = L^T L` of a joint-space inertia matrix with branch-induced sparsity (Featherstone 2005;
/// RBDA sec. 6.5, Tables 6.3 and 6.4): in tree order of the dofs, `L[i][j]` is nonzero only where dof
/// `j` is an ancestor of (or equal to) dof `i`, and the factorisation has no fill-in. Cost
/// `O(n d^2)` with `d` the depth of the tree, against `O(n^3)` for dense Cholesky; bodies on separate
/// trees (the astronaut, the bar, the satellite) never meet.
///
/// Storage is by rows: row `i` holds `L[i][a]` for the strict ancestors `a` of dof `i`, nearest
/// first, so the row of an ancestor `a_p` of `i` is exactly the tail `a_{p+1}, a_{p+2}, ...` of row
/// `i` and every update is a slice operation.
#[derive(Clone, Debug)]
pub(crate) struct TreeFactor {
    n: usize,
    /// Tree position -> model velocity index.
    perm: Vec<usize>,
    /// Row `i` spans `off[i]..off[i + 1]` of `anc` and `lower`.
    off: Vec<usize>,
    /// Strict ancestors of each dof (tree positions), nearest first.
    anc: Vec<usize>,
    /// `L[i][anc]` in the same layout.
    lower: Vec<f64>,
    /// `L[i][i]`.
    diag: Vec<f64>,
    tmp: Vec<f64>,
    /// Row-major `n x BLOCK` scratch of [`Self::solve_lt_columns`].
    block: Vec<f64>,
}

/// Columns solved together by [`TreeFactor::solve_lt_columns`]: one weld's six rows.
const BLOCK: usize = 6;

impl TreeFactor {
    /// The dof tree of `model` (bodies are stored parents first, so body order is a topological order).
    pub(crate) fn new(model: &Model) -> Self {
        let n = model.nv;
        let mut perm = Vec::with_capacity(n);
        let mut parent = Vec::with_capacity(n);
        // Tree position of the last dof of each body.
        let mut last = vec![NONE; model.n_bodies()];
        for (i, b) in model.bodies.iter().enumerate().skip(1) {
            let mut up = if b.parent == 0 { NONE } else { last[b.parent] };
            for k in 0..b.joint.nv() {
                parent.push(up);
                up = perm.len();
                perm.push(b.idx_v + k);
            }
            last[i] = if b.joint.nv() > 0 { up } else { last[b.parent] };
        }
        assert_eq!(
            perm.len(),
            n,
            "every velocity coordinate belongs to one joint"
        );
        let mut off = vec![0];
        let mut anc = Vec::new();
        for i in 0..n {
            let mut a = parent[i];
            while a != NONE {
                anc.push(a);
                a = parent[a];
            }
            off.push(anc.len());
        }
        let lower = vec![0.0; anc.len()];
        Self {
            n,
            perm,
            off,
            anc,
            lower,
            diag: vec![0.0; n],
            tmp: vec![0.0; n],
            block: vec![0.0; n * BLOCK],
        }
    }

    /// Factorises `m` (model order). Returns the model index of the first non-positive pivot.
    pub(crate) fn factor(&mut self, m: &DMatrix<f64>) -> Result<(), usize> {
        let n = self.n;
        for k in 0..n {
            let pk = self.perm[k];
            self.diag[k] = m[(pk, pk)];
            for p in self.off[k]..self.off[k + 1] {
                self.lower[p] = m[(pk, self.perm[self.anc[p]])];
            }
        }
        for k in (0..n).rev() {
            let d = self.diag[k];
            if d.is_nan() || d <= 0.0 {
                return Err(self.perm[k]);
            }
            let d = d.sqrt();
            self.diag[k] = d;
            let (lo, hi) = (self.off[k], self.off[k + 1]);
            let (before, row_k) = self.lower.split_at_mut(lo);
            let row_k = &mut row_k[..hi - lo];
            for x in row_k.iter_mut() {
                *x /= d;
            }
            for (p, &i) in self.anc[lo..hi].iter().enumerate() {
                let lki = row_k[p];
                self.diag[i] -= lki * lki;
                // Row i covers exactly the ancestors after position p of row k.
                let row_i = &mut before[self.off[i]..self.off[i + 1]];
                for (x, &lkj) in row_i.iter_mut().zip(&row_k[p + 1..]) {
                    *x -= lki * lkj;
                }
            }
        }
        Ok(())
    }

    /// Solves `L^T w = b` for `b` in model order; `w` (tree order) is written to `out`.
    pub(crate) fn solve_lt(&self, b: &[f64], out: &mut [f64]) {
        for (k, &p) in self.perm.iter().enumerate() {
            out[k] = b[p];
        }
        // Rows after the last nonzero stay zero: the recursion only runs toward ancestors, which
        // come earlier in tree order.
        let top = out.iter().rposition(|&x| x != 0.0).map_or(0, |i| i + 1);
        for i in (0..top).rev() {
            let x = out[i] / self.diag[i];
            out[i] = x;
            if x != 0.0 {
                let (lo, hi) = (self.off[i], self.off[i + 1]);
                for (&j, &l) in self.anc[lo..hi].iter().zip(&self.lower[lo..hi]) {
                    out[j] -= l * x;
                }
            }
        }
    }

    /// [`Self::solve_lt`] for every column of `b` (model order, `n x nc`) into the columns of
    /// `out` (tree order), six columns at a time: each ancestor update is then one six-wide
    /// operation on a row of a row-major block instead of six scattered ones. Every column gets
    /// the same operations in the same order as from [`Self::solve_lt`].
    pub(crate) fn solve_lt_columns(&mut self, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
        let n = self.n;
        let nc = b.ncols();
        let mut blk = std::mem::take(&mut self.block);
        blk.resize(n * BLOCK, 0.0);
        let (bd, od) = (b.as_slice(), out.as_mut_slice());
        let mut c0 = 0;
        while c0 < nc {
            let width = (nc - c0).min(BLOCK);
            let mut top = 0;
            for (k, &p) in self.perm.iter().enumerate() {
                let row = &mut blk[k * BLOCK..k * BLOCK + BLOCK];
                for c in 0..BLOCK {
                    row[c] = if c < width { bd[(c0 + c) * n + p] } else { 0.0 };
                }
                if row.iter().any(|&x| x != 0.0) {
                    top = k + 1;
                }
            }
            for i in (0..top).rev() {
                let d = self.diag[i];
                let mut x = [0.0; BLOCK];
                for c in 0..BLOCK {
                    x[c] = blk[i * BLOCK + c] / d;
                    blk[i * BLOCK + c] = x[c];
                }
                if x.iter().any(|&v| v != 0.0) {
                    let (lo, hi) = (self.off[i], self.off[i + 1]);
                    for (&j, &l) in self.anc[lo..hi].iter().zip(&self.lower[lo..hi]) {
                        let row = &mut blk[j * BLOCK..j * BLOCK + BLOCK];
                        for c in 0..BLOCK {
                            row[c] -= l * x[c];
                        }
                    }
                }
            }
            for c in 0..width {
                let col = &mut od[(c0 + c) * n..(c0 + c + 1) * n];
                for (k, v) in col.iter_mut().enumerate() {
                    *v = blk[k * BLOCK + c];
                }
            }
            c0 += width;
        }
        self.block = blk;
    }

    /// Solves `L x = w` for `w` in tree order (overwritten); `x` is written to `out` in model order.
    pub(crate) fn solve_l(&self, w: &mut [f64], out: &mut [f64]) {
        for i in 0..self.n {
            let (lo, hi) = (self.off[i], self.off[i + 1]);
            let mut y = w[i];
            for (&j, &l) in self.anc[lo..hi].iter().zip(&self.lower[lo..hi]) {
                y -= l * w[j];
            }
            w[i] = y / self.diag[i];
        }
        for (k, &p) in self.perm.iter().enumerate() {
            out[p] = w[k];
        }
    }

    /// Solves `M x = b` in place (model order).
    pub(crate) fn solve_in_place(&mut self, b: &mut [f64]) {
        let mut tmp = std::mem::take(&mut self.tmp);
        self.solve_lt(b, &mut tmp);
        self.solve_l(&mut tmp, b);
        self.tmp = tmp;
    }
}

/// `s = W^T W` (lower triangle and its mirror) for the `nv x nc` matrix `w`. Each column's dot
/// products run only over the rows between its first and last nonzero entries (for
/// `W = L^-T J^T` in tree order a weld's columns are nonzero on the dofs between it and the root,
/// and the bodies no weld touches, such as the satellite, come last), with four partial sums so
/// that the products do not wait on one addition chain.
pub(crate) fn gram_in_place(w: &DMatrix<f64>, s: &mut DMatrix<f64>) {
    let (nv, nc) = (w.nrows(), w.ncols());
    let data = w.as_slice();
    // Column ranges [lo, hi) of the nonzero entries; nc is small (3 welds: 18), so a fixed array
    // covers it and larger systems fall back to the full range.
    const MAX_RANGES: usize = 64;
    let mut ranges = [(0usize, nv); MAX_RANGES];
    if nc <= MAX_RANGES {
        for (c, r) in ranges.iter_mut().enumerate().take(nc) {
            let col = &data[c * nv..(c + 1) * nv];
            *r = match col.iter().position(|&x| x != 0.0) {
                Some(lo) => (
                    lo,
                    col.iter().rposition(|&x| x != 0.0).map_or(lo, |i| i + 1),
                ),
                None => (0, 0),
            };
        }
    }
    for a in 0..nc {
        let ra = if nc <= MAX_RANGES { ranges[a] } else { (0, nv) };
        for b in 0..=a {
            let rb = if nc <= MAX_RANGES { ranges[b] } else { (0, nv) };
            let (lo, hi) = (ra.0.max(rb.0), ra.1.min(rb.1));
            let v = if lo < hi {
                dot4(
                    &data[a * nv + lo..a * nv + hi],
                    &data[b * nv + lo..b * nv + hi],
                )
            } else {
                0.0
            };
            s[(a, b)] = v;
            s[(b, a)] = v;
        }
    }
}

/// `x . y` with four partial sums (`x`, `y` of equal length).
fn dot4(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        acc[0] += a[0] * b[0];
        acc[1] += a[1] * b[1];
        acc[2] += a[2] * b[2];
        acc[3] += a[3] * b[3];
    }
    let mut tail = 0.0;
    for (a, b) in xr.iter().zip(yr) {
        tail += a * b;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Semidefinite Cholesky `a = L L^T` in place (symmetric `a`, `n x n`): a pivot below
/// `rel_tol * max(diag)` marks its row as dependent (`active[j] = false`, column zeroed) instead of
/// failing. Returns the rank; with `rel_tol = 0` and an SPD `a` it is the plain Cholesky factor.
pub(crate) fn cholesky_semidefinite_in_place(
    a: &mut DMatrix<f64>,
    rel_tol: f64,
    active: &mut [bool],
) -> usize {
    let n = a.nrows();
    let s = a.as_mut_slice();
    let max_diag = (0..n).map(|j| s[j * n + j].abs()).fold(0.0, f64::max);
    let threshold = rel_tol * max_diag.max(f64::MIN_POSITIVE);
    let mut rank = 0;
    for j in 0..n {
        let mut d = s[j * n + j];
        for k in 0..j {
            d -= s[k * n + j] * s[k * n + j];
        }
        if d.is_nan() || d <= threshold {
            active[j] = false;
            for i in j..n {
                s[j * n + i] = 0.0;
            }
            continue;
        }
        active[j] = true;
        rank += 1;
        let d = d.sqrt();
        s[j * n + j] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut v = s[j * n + i];
            for k in 0..j {
                v -= s[k * n + i] * s[k * n + j];
            }
            s[j * n + i] = v * inv;
        }
    }
    rank
}

/// Solves `L L^T x = b` in place (`b` becomes `x`) with the factor from [`cholesky_semidefinite_in_place`]; with
/// `active`, inactive rows of a semidefinite factor give `x = 0`.
pub(crate) fn cholesky_solve_in_place(l: &DMatrix<f64>, active: Option<&[bool]>, b: &mut [f64]) {
    let n = l.nrows();
    let s = l.as_slice();
    let on = |j: usize| active.is_none_or(|a| a[j]);
    // Forward: L y = b.
    for j in 0..n {
        if !on(j) {
            b[j] = 0.0;
            continue;
        }
        let yj = b[j] / s[j * n + j];
        b[j] = yj;
        for i in j + 1..n {
            b[i] -= s[j * n + i] * yj;
        }
    }
    // Backward: L^T x = y.
    for j in (0..n).rev() {
        if !on(j) {
            b[j] = 0.0;
            continue;
        }
        let mut v = b[j];
        for i in j + 1..n {
            v -= s[j * n + i] * b[i];
        }
        b[j] = v / s[j * n + j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Roundoff on well-conditioned 6 x 6 systems.
    const TOL_SOLVE: f64 = 1e-12;

    fn spd(n: usize, seed: u64) -> DMatrix<f64> {
        let mut x = seed;
        let mut rnd = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let b = DMatrix::from_fn(n, n, |_, _| rnd());
        &b * b.transpose() + DMatrix::identity(n, n)
    }

    #[test]
    fn solve_matches_nalgebra() {
        let a = spd(6, 3);
        let rhs: Vec<f64> = (0..6).map(|i| i as f64 - 2.5).collect();
        let expected = a
            .clone()
            .cholesky()
            .unwrap()
            .solve(&nalgebra::DVector::from_vec(rhs.clone()));
        let mut l = a.clone();
        let mut active = [true; 6];
        assert_eq!(cholesky_semidefinite_in_place(&mut l, 0.0, &mut active), 6);
        let mut x = rhs;
        cholesky_solve_in_place(&l, None, &mut x);
        for i in 0..6 {
            assert!(
                (x[i] - expected[i]).abs() < TOL_SOLVE,
                "{i}: {} vs {}",
                x[i],
                expected[i]
            );
        }
    }

    #[test]
    fn tree_factor_matches_dense_solve_on_a_branched_tree() {
        use crate::crba::crba;
        use crate::{JointModel, ModelBuilder, SpatialInertia, Transform, Workspace};
        use nalgebra::{DVector, Matrix3, Vector3};
        // Three branches off a free base, a free body on its own, and a shuffled coordinate order.
        let mut b = ModelBuilder::new();
        let inertia = |m: f64| {
            SpatialInertia::new(
                m,
                Vector3::new(0.1, -0.2, 0.05),
                Matrix3::from_diagonal(&Vector3::new(0.3, 0.2, 0.25)),
            )
        };
        let off = |x: f64, y: f64| Transform::from_translation(Vector3::new(x, y, 0.1));
        let base = b
            .add_body(
                "base",
                0,
                JointModel::Free,
                Transform::identity(),
                inertia(5.0),
            )
            .unwrap();
        let a1 = b
            .add_body(
                "a1",
                base,
                JointModel::Spherical { inverted: false },
                off(0.3, 0.0),
                inertia(1.0),
            )
            .unwrap();
        b.add_body(
            "a2",
            a1,
            JointModel::Revolute { axis: Vector3::z() },
            off(0.2, 0.1),
            inertia(0.5),
        )
        .unwrap();
        let c1 = b
            .add_body(
                "c1",
                base,
                JointModel::Spherical { inverted: true },
                off(-0.3, 0.0),
                inertia(1.2),
            )
            .unwrap();
        b.add_body(
            "c2",
            c1,
            JointModel::Revolute { axis: Vector3::x() },
            off(0.0, -0.4),
            inertia(0.7),
        )
        .unwrap();
        b.add_body(
            "d1",
            base,
            JointModel::Revolute { axis: Vector3::y() },
            off(0.0, 0.5),
            inertia(0.9),
        )
        .unwrap();
        b.add_body(
            "lone",
            0,
            JointModel::Free,
            Transform::identity(),
            inertia(2.0),
        )
        .unwrap();
        let model = b.build_with_order(&[6, 3, 1, 7, 5, 2, 4]).unwrap();
        let mut ws = Workspace::new(&model);
        let mut x: u64 = 7;
        let q = crate::configuration::random_configuration(&model, || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        });
        let m = crba(&model, &mut ws, &q).clone();
        let rhs = DVector::from_fn(model.nv, |i, _| (i as f64 * 0.7).sin());
        let expected = m.clone().cholesky().unwrap().solve(&rhs);
        let mut tree = TreeFactor::new(&model);
        tree.factor(&m).unwrap();
        let mut got = rhs.clone();
        tree.solve_in_place(got.as_mut_slice());
        assert!(
            (&got - &expected).amax() < TOL_SOLVE * expected.amax().max(1.0),
            "{got} vs {expected}"
        );
        // W^T W = M^-1 in the constraint space: for J^T = I, W^T W = M^-1.
        let n = model.nv;
        let mut w = DMatrix::zeros(n, n);
        for c in 0..n {
            let e = DVector::from_fn(n, |i, _| if i == c { 1.0 } else { 0.0 });
            tree.solve_lt(e.as_slice(), w.column_mut(c).as_mut_slice());
        }
        let minv = m.clone().try_inverse().unwrap();
        assert!((w.transpose() * &w - &minv).amax() < 1e-10 * minv.amax());
        // The blocked solve gives the same columns, bit for bit, for any number of columns
        // (a partial last block included), and the sparse Gram matrix the dense one.
        let b = DMatrix::from_fn(n, 9, |i, c| {
            if (i + c) % 4 == 0 {
                0.0
            } else {
                ((i * 3 + c * 5) as f64).cos()
            }
        });
        let mut one = DMatrix::zeros(n, 9);
        for c in 0..9 {
            tree.solve_lt(b.column(c).as_slice(), one.column_mut(c).as_mut_slice());
        }
        let mut blocked = DMatrix::from_element(n, 9, f64::NAN);
        tree.solve_lt_columns(&b, &mut blocked);
        for (x, y) in one.iter().zip(blocked.iter()) {
            assert!(x == y, "{x} vs {y}");
        }
        let mut s = DMatrix::zeros(9, 9);
        gram_in_place(&blocked, &mut s);
        let dense = blocked.transpose() * &blocked;
        assert!((s - &dense).amax() < 1e-13 * dense.amax());
    }

    #[test]
    fn semidefinite_drops_dependent_rows() {
        // Rows 0..3 of J independent, row 3 = row 0 + row 1: S = J J^T has rank 3.
        let mut j = DMatrix::from_fn(4, 5, |r, c| ((r * 7 + c * 3) % 5) as f64 - 2.0);
        let (r0, r1) = (j.row(0).clone_owned(), j.row(1).clone_owned());
        j.set_row(3, &(r0 + r1));
        let s = &j * j.transpose();
        let mut l = s.clone();
        let mut active = [true; 4];
        let rank = cholesky_semidefinite_in_place(&mut l, 1e-12, &mut active);
        assert_eq!(rank, 3);
        assert_eq!(active, [true, true, true, false]);
        // A consistent right-hand side (in the range of S) is solved exactly.
        let lam = nalgebra::DVector::from_vec(vec![0.3, -1.0, 2.0, 0.0]);
        let rhs = &s * &lam;
        let mut x = rhs.as_slice().to_vec();
        cholesky_solve_in_place(&l, Some(&active), &mut x);
        let back = &s * nalgebra::DVector::from_vec(x);
        assert!((back - rhs).amax() < 1e-10);
        // A negative pivot of an indefinite matrix marks its row as dependent.
        let mut bad = DMatrix::from_row_slice(3, 3, &[4.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        bad[(1, 1)] = 0.5; // 0.5 - 2^2 / 4 < 0
        let mut active = [true; 3];
        assert_eq!(
            cholesky_semidefinite_in_place(&mut bad, 0.0, &mut active),
            2
        );
        assert_eq!(active, [true, false, true]);
    }
}
