//! Allocation-free dense factorisations of the posture's KKT matrix `[W J^T; J 0]` (n = 31 angles,
//! m = 18 closure rows), through the Schur complement `S = J W^-1 J^T`, on preallocated row-major
//! buffers. Same algebra as the `nalgebra`-based [`super::Kkt`] (the fallback), in fewer
//! operations: for symmetric `W = U^T U` (right-looking row Cholesky, contiguous row updates) the
//! factor gives `Z = U^-T J^T` by forward substitution only and `S = Z^T Z`, and every solve is one
//! forward and one back substitution. Results agree with a whole-matrix LU to roundoff (module tests).

// Index loops read several same-length arrays at once (the usual dense linear-algebra form).
#![allow(clippy::needless_range_loop)]

/// Workspace and factors; `factor_*` return `false` when the Schur path does not apply (the caller
/// falls back to [`super::Kkt`], which ends in a whole-matrix LU).
pub(super) struct DenseKkt {
    n: usize,
    m: usize,
    /// `J`, m x n row-major (row r = constraint r).
    jac: Vec<f64>,
    /// Symmetric case: the Cholesky factor `U` of `W + rho J^T J = U^T U` (upper, row-major). General case: the
    /// packed LU of `P W` (unit lower below the diagonal, U on and above).
    f: Vec<f64>,
    piv: Vec<usize>,
    /// Symmetric: `Z = L^-1 J^T`. General: `V = W^-1 J^T`. n x m row-major.
    z: Vec<f64>,
    /// Factor of `S` (m x m): Cholesky (symmetric) or packed LU (general) with `piv_s`.
    s: Vec<f64>,
    /// `J^T J` (n x n), for the augmented factorisations.
    jtj: Vec<f64>,
    piv_s: Vec<usize>,
    rho: f64,
    general: bool,
    tmp_n: Vec<f64>,
    tmp_m: Vec<f64>,
}

/// `a . b` with four partial sums (independent dependency chains; roundoff-level reordering).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let k = a.len().min(b.len());
    let (a, b) = (&a[..k], &b[..k]);
    let mut acc = [0.0; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    let mut tail = 0.0;
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        tail += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Right-hand sides of the multi-RHS solves: the closure rows, a compile-time length so that the
/// row operations below unroll and vectorise.
const M: usize = super::N_CONSTRAINTS;

/// `y[..M] += alpha x[..M]` (fixed length).
#[inline(always)]
fn axpy_m(alpha: f64, x: &[f64], y: &mut [f64]) {
    let (x, y) = (&x[..M], &mut y[..M]);
    for k in 0..M {
        y[k] += alpha * x[k];
    }
}

/// `x[..M] . y[..M]` (fixed length, four partial sums).
#[inline(always)]
fn dot_m(x: &[f64], y: &[f64]) -> f64 {
    let (x, y) = (&x[..M], &y[..M]);
    let mut acc = [0.0; 4];
    for k in 0..M / 4 {
        for l in 0..4 {
            acc[l] += x[4 * k + l] * y[4 * k + l];
        }
    }
    let mut tail = 0.0;
    for k in 4 * (M / 4)..M {
        tail += x[k] * y[k];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `y += alpha x`.
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// In-place Cholesky `A = U^T U` of the row-major `a` (k x k, upper triangle read and written,
/// the strict lower triangle left as it was), right-looking so that every update is a contiguous
/// row operation; `false` if not positive definite.
fn cholesky(a: &mut [f64], k: usize) -> bool {
    for j in 0..k {
        let d = a[j * k + j];
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j * k + j] = d;
        for x in &mut a[j * k + j + 1..(j + 1) * k] {
            *x /= d;
        }
        let (top, bottom) = a.split_at_mut((j + 1) * k);
        let row_j = &top[j * k..];
        for i in j + 1..k {
            let uji = row_j[i];
            if uji != 0.0 {
                let off = (i - j - 1) * k;
                axpy(-uji, &row_j[i..k], &mut bottom[off + i..off + k]);
            }
        }
    }
    true
}

/// `b <- U^-T b` for the upper row-major factor `u` (k x k).
fn forward(u: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let bi = b[i] / u[i * k + i];
        b[i] = bi;
        if bi != 0.0 {
            axpy(-bi, &u[i * k + i + 1..(i + 1) * k], &mut b[i + 1..k]);
        }
    }
}

/// `b <- U^-1 b` for the upper row-major factor `u` (k x k).
fn backward_t(u: &[f64], k: usize, b: &mut [f64]) {
    for i in (0..k).rev() {
        b[i] = (b[i] - dot(&u[i * k + i + 1..(i + 1) * k], &b[i + 1..k])) / u[i * k + i];
    }
}

/// `B <- U^-T B` for `B` (k x M row-major) and the upper row-major factor `u`.
fn forward_multi_ut(u: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let (head, rest) = b.split_at_mut((i + 1) * M);
        let bi = &mut head[i * M..];
        let d = 1.0 / u[i * k + i];
        bi[..M].iter_mut().for_each(|x| *x *= d);
        for (p, &uip) in u[i * k + i + 1..(i + 1) * k].iter().enumerate() {
            if uip != 0.0 {
                axpy_m(-uip, bi, &mut rest[p * M..]);
            }
        }
    }
}

/// `B <- L^-1 B` for `B` (k x M, row-major: row i holds unknown i of all M right-hand sides) and
/// the lower row-major factor `l`; `unit` for a unit diagonal (the LU's `L`).
fn forward_multi(l: &[f64], k: usize, b: &mut [f64], unit: bool) {
    let r = M;
    for i in 0..k {
        let (done, rest) = b.split_at_mut(i * r);
        let bi = &mut rest[..r];
        for (p, &lp) in l[i * k..i * k + i].iter().enumerate() {
            if lp != 0.0 {
                axpy_m(-lp, &done[p * r..], bi);
            }
        }
        if !unit {
            let d = 1.0 / l[i * k + i];
            bi[..M].iter_mut().for_each(|x| *x *= d);
        }
    }
}

/// `B <- U^-1 B` for the packed upper factor of an LU (`B` as in [`forward_multi`]).
fn backward_multi(u: &[f64], k: usize, b: &mut [f64]) {
    let r = M;
    for i in (0..k).rev() {
        let (head, done) = b.split_at_mut((i + 1) * r);
        let bi = &mut head[i * r..];
        for (p, &up) in u[i * k + i + 1..i * k + k].iter().enumerate() {
            if up != 0.0 {
                axpy_m(-up, &done[p * r..], bi);
            }
        }
        let d = 1.0 / u[i * k + i];
        bi[..M].iter_mut().for_each(|x| *x *= d);
    }
}

/// In-place LU with partial pivoting (largest magnitude in the column, as `nalgebra`), packed;
/// `false` if a pivot is zero (singular).
fn lu(a: &mut [f64], k: usize, piv: &mut [usize]) -> bool {
    for c in 0..k {
        let mut p = c;
        let mut best = a[c * k + c].abs();
        for r in c + 1..k {
            let v = a[r * k + c].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        piv[c] = p;
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if p != c {
            for j in 0..k {
                a.swap(c * k + j, p * k + j);
            }
        }
        let d = 1.0 / a[c * k + c];
        for r in c + 1..k {
            let (top, bottom) = a.split_at_mut(r * k);
            let f = bottom[c] * d;
            bottom[c] = f;
            if f != 0.0 {
                axpy(-f, &top[c * k + c + 1..c * k + k], &mut bottom[c + 1..k]);
            }
        }
    }
    true
}

/// `b <- (P A)^-1 P b` from the packed LU.
fn lu_solve(a: &[f64], k: usize, piv: &[usize], b: &mut [f64]) {
    for (c, &p) in piv.iter().enumerate().take(k) {
        b.swap(c, p);
    }
    for i in 0..k {
        b[i] -= dot(&a[i * k..i * k + i], &b[..i]);
    }
    for i in (0..k).rev() {
        let (head, tail) = b.split_at_mut(i + 1);
        head[i] = (head[i] - dot(&a[i * k + i + 1..i * k + k], tail)) / a[i * k + i];
    }
}

impl DenseKkt {
    /// Workspace for `n` angles; the closure rows are [`M`].
    pub(super) fn new(n: usize) -> Self {
        let m = M;
        DenseKkt {
            n,
            m,
            jac: vec![0.0; m * n],
            f: vec![0.0; n * n],
            piv: vec![0; n],
            z: vec![0.0; m * n],
            s: vec![0.0; m * m],
            jtj: vec![0.0; n * n],
            piv_s: vec![0; m],
            rho: 0.0,
            general: false,
            tmp_n: vec![0.0; n],
            tmp_m: vec![0.0; m],
        }
    }

    fn load_jac(&mut self, jac: &nalgebra::DMatrix<f64>) {
        let n = self.n;
        for r in 0..self.m {
            for j in 0..n {
                self.jac[r * n + j] = jac[(r, j)];
            }
        }
    }

    /// `Z <- J^T` (n x m row-major).
    fn load_jac_t(&mut self) {
        let (n, m) = (self.n, self.m);
        for i in 0..n {
            for r in 0..m {
                self.z[i * m + r] = self.jac[r * n + i];
            }
        }
    }

    /// Symmetric `W`: Cholesky of `W + rho J^T J` for `rho` = 0, 10 and 1000 times the largest
    /// diagonal entry (the sequence of [`super::Kkt`]), then of `S`.
    pub(super) fn factor_symmetric(
        &mut self,
        w: &nalgebra::DMatrix<f64>,
        jac: &nalgebra::DMatrix<f64>,
    ) -> bool {
        let (n, m) = (self.n, self.m);
        self.general = false;
        self.load_jac(jac);
        let scale = (0..n).map(|i| w[(i, i)].abs()).fold(0.0, f64::max);
        let mut have_jtj = false;
        for rho in [0.0, 10.0 * scale, 1000.0 * scale] {
            if rho != 0.0 && !have_jtj {
                // J^T J by rows of J (each entry summed over r in order).
                self.jtj.fill(0.0);
                for r in 0..m {
                    let row = &self.jac[r * n..r * n + n];
                    for (i, &ji) in row.iter().enumerate() {
                        if ji != 0.0 {
                            axpy(ji, row, &mut self.jtj[i * n..i * n + n]);
                        }
                    }
                }
                have_jtj = true;
            }
            for i in 0..n {
                for j in i..n {
                    let mut v = w[(i, j)];
                    if rho != 0.0 {
                        v += self.jtj[i * n + j] * rho;
                    }
                    self.f[i * n + j] = v;
                }
            }
            if !cholesky(&mut self.f, n) {
                continue;
            }
            self.load_jac_t();
            forward_multi_ut(&self.f, n, &mut self.z);
            self.s.fill(0.0);
            for i in 0..n {
                let zi = &self.z[i * m..i * m + m];
                for r in 0..m {
                    axpy_m(zi[r], zi, &mut self.s[r * m..]);
                }
            }
            if cholesky(&mut self.s, m) {
                self.rho = rho;
                return true;
            }
        }
        false
    }

    /// General `W`: LU of `W`, `v_r = W^-1 J_r`, LU of `S = J V`.
    pub(super) fn factor_general(
        &mut self,
        w: &nalgebra::DMatrix<f64>,
        jac: &nalgebra::DMatrix<f64>,
    ) -> bool {
        let (n, m) = (self.n, self.m);
        self.general = true;
        self.rho = 0.0;
        self.load_jac(jac);
        for i in 0..n {
            for j in 0..n {
                self.f[i * n + j] = w[(i, j)];
            }
        }
        if !lu(&mut self.f, n, &mut self.piv) {
            return false;
        }
        self.load_jac_t();
        for (c, &p) in self.piv.iter().enumerate() {
            if p != c {
                for r in 0..m {
                    self.z.swap(c * m + r, p * m + r);
                }
            }
        }
        forward_multi(&self.f, n, &mut self.z, true);
        backward_multi(&self.f, n, &mut self.z);
        self.s.fill(0.0);
        for r in 0..m {
            for i in 0..n {
                let jri = self.jac[r * n + i];
                if jri != 0.0 {
                    axpy_m(jri, &self.z[i * m..], &mut self.s[r * m..]);
                }
            }
        }
        lu(&mut self.s, m, &mut self.piv_s)
    }

    /// `[x; y]` with `W x + J^T y = r1`, `J x = r2` (written into `x`, `y`).
    pub(super) fn solve(&mut self, r1: &[f64], r2: &[f64], x: &mut [f64], y: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let u = &mut self.tmp_n;
        u.copy_from_slice(r1);
        if self.rho != 0.0 {
            for r in 0..m {
                let a = r2[r] * self.rho;
                for (uj, jj) in u.iter_mut().zip(&self.jac[r * n..r * n + n]) {
                    *uj += jj * a;
                }
            }
        }
        let t = &mut self.tmp_m;
        if self.general {
            lu_solve(&self.f, n, &self.piv, u);
            for r in 0..m {
                t[r] = dot(&self.jac[r * n..r * n + n], u) - r2[r];
            }
            lu_solve(&self.s, m, &self.piv_s, t);
            for i in 0..n {
                x[i] = u[i] - dot_m(&self.z[i * m..], t);
            }
        } else {
            forward(&self.f, n, u);
            for (ti, r2i) in t.iter_mut().zip(r2) {
                *ti = -r2i;
            }
            for i in 0..n {
                axpy_m(u[i], &self.z[i * m..], t);
            }
            forward(&self.s, m, t);
            backward_t(&self.s, m, t);
            for i in 0..n {
                u[i] -= dot_m(&self.z[i * m..], t);
            }
            backward_t(&self.f, n, u);
            x.copy_from_slice(u);
        }
        y.copy_from_slice(t);
    }
}

#[cfg(test)]
mod tests {
    use super::DenseKkt;
    use nalgebra::{DMatrix, DVector};

    /// Roundoff bound of the 49 x 49 solves against a whole-matrix LU (condition ~1e3 here).
    const ROUNDOFF: f64 = 1e-11;

    /// A deterministic pseudo-random matrix in [-1, 1).
    fn matrix(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
        let mut x = seed;
        DMatrix::from_fn(rows, cols, |_, _| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
    }

    fn reference(
        w: &DMatrix<f64>,
        j: &DMatrix<f64>,
        r1: &DVector<f64>,
        r2: &DVector<f64>,
    ) -> DVector<f64> {
        let (n, m) = (w.nrows(), j.nrows());
        let mut k = DMatrix::zeros(n + m, n + m);
        k.view_mut((0, 0), (n, n)).copy_from(w);
        k.view_mut((0, n), (n, m)).copy_from(&j.transpose());
        k.view_mut((n, 0), (m, n)).copy_from(j);
        let mut rhs = DVector::zeros(n + m);
        rhs.rows_mut(0, n).copy_from(r1);
        rhs.rows_mut(n, m).copy_from(r2);
        k.lu().solve(&rhs).expect("invertible")
    }

    fn check(d: &mut DenseKkt, w: &DMatrix<f64>, j: &DMatrix<f64>) {
        let (n, m) = (w.nrows(), j.nrows());
        let r1 = DVector::from_column_slice(matrix(n, 1, 7).as_slice());
        let r2 = DVector::from_column_slice(matrix(m, 1, 8).as_slice());
        let want = reference(w, j, &r1, &r2);
        let (mut x, mut y) = (vec![0.0; n], vec![0.0; m]);
        d.solve(r1.as_slice(), r2.as_slice(), &mut x, &mut y);
        let got: Vec<f64> = x.iter().chain(&y).copied().collect();
        let err = (DVector::from_vec(got) - &want).amax() / want.amax();
        assert!(err < ROUNDOFF, "relative error {err:e}");
    }

    #[test]
    fn symmetric_general_and_augmented_paths_match_a_whole_matrix_lu() {
        let (n, m) = (31, 18);
        let j = matrix(m, n, 1);
        let a = matrix(n, n, 2);
        let spd = &a * a.transpose() + DMatrix::identity(n, n) * 5.0;
        let mut d = DenseKkt::new(n);
        assert!(d.factor_symmetric(&spd, &j));
        assert_eq!(d.rho, 0.0);
        check(&mut d, &spd, &j);
        // Indefinite W with a positive reduced Hessian: needs the augmented (rho > 0) system.
        let mut indefinite = spd.clone();
        for k in 0..m {
            let jk = j.row(k).transpose();
            indefinite -= &jk * jk.transpose() * 20.0;
        }
        assert!(d.factor_symmetric(&indefinite, &j));
        assert!(d.rho > 0.0);
        check(&mut d, &indefinite, &j);
        // Non-symmetric W (the path matrix): LU with pivoting.
        let general = &spd + (matrix(n, n, 3) - matrix(n, n, 3).transpose()) * 2.0;
        assert!(d.factor_general(&general, &j));
        check(&mut d, &general, &j);
    }
}
