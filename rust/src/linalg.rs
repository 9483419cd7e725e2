//! Small dense linear algebra helpers on row-major slices and nalgebra matrices.
//!
//! Linear solves and inverses are nalgebra's (LU with partial pivoting); eigenvalues
//! are nalgebra's real Schur form after a Parlett-Reinsch balancing done here.

use crate::error::{CoreError, CoreResult};
use crate::poly::Poly;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Row-major slice (n x n) to an nalgebra matrix.
pub fn to_dmatrix(n_rows: usize, n_cols: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(n_rows, n_cols, data)
}

/// nalgebra matrix to a row-major vector.
pub fn to_row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.nrows() * m.ncols());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out.push(m[(i, j)]);
        }
    }
    out
}

/// Reciprocal condition estimate in the 1-norm from an explicit inverse.
pub fn rcond_1(a: &DMatrix<f64>, ainv: &DMatrix<f64>) -> f64 {
    let norm1 = |m: &DMatrix<f64>| {
        (0..m.ncols())
            .map(|j| m.column(j).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let p = norm1(a) * norm1(ainv);
    if p.is_finite() && p > 0.0 {
        1.0 / p
    } else {
        0.0
    }
}

/// Inverse of a real square matrix, refusing (numerically) singular ones.
pub fn inverse(what: &str, a: &DMatrix<f64>) -> CoreResult<DMatrix<f64>> {
    let n = a.nrows();
    let inv = a
        .clone()
        .try_inverse()
        .ok_or_else(|| CoreError::singular(what, "the matrix is exactly singular".to_string()))?;
    let rc = rcond_1(a, &inv);
    if rc.is_nan() || rc <= 1e3 * f64::EPSILON || n == 0 {
        return Err(CoreError::singular(
            what,
            format!("the matrix is numerically singular (reciprocal condition number {rc:.3e})"),
        ));
    }
    Ok(inv)
}

/// Parlett-Reinsch balancing by powers of two (diagonal similarity), in place.
pub fn balance(a: &mut DMatrix<f64>) {
    let n = a.nrows();
    let radix = 2.0f64;
    let sqrdx = radix * radix;
    for _ in 0..200 {
        let mut converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / radix;
            while c < g {
                f *= radix;
                c *= sqrdx;
            }
            g = r * radix;
            while c > g {
                f /= radix;
                c /= sqrdx;
            }
            if (c + r) / f < 0.95 * s {
                converged = false;
                let g = 1.0 / f;
                for j in 0..n {
                    a[(i, j)] *= g;
                }
                for j in 0..n {
                    a[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
}

/// Eigenvalues of a real square matrix (balanced first), sorted by
/// increasing modulus and, for equal modulus, positive imaginary part first.
pub fn eigenvalues(a: &DMatrix<f64>) -> CoreResult<Vec<Complex64>> {
    if a.nrows() != a.ncols() {
        return Err(CoreError::invalid(
            "matrix",
            "eigenvalues need a square matrix",
        ));
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::invalid("matrix", "entries must be finite"));
    }
    if a.nrows() == 0 {
        return Ok(vec![]);
    }
    let mut b = a.clone();
    balance(&mut b);
    // A bounded QR iteration (`complex_eigenvalues` iterates without end on a matrix
    // it cannot split, such as the one of the test below): 30 iterations per eigenvalue,
    // LAPACK's limit in dhseqr; past it, an error instead of a hang.
    let n = b.nrows();
    let sweeps = 30 * n.max(1);
    let schur = nalgebra::linalg::Schur::try_new(b, f64::EPSILON, sweeps);
    let Some(schur) = schur else {
        return Err(CoreError::NoConvergence {
            msg: format!(
                "the eigenvalue iteration of a {n} x {n} matrix did not converge in {} iterations",
                30 * n.max(1)
            ),
        });
    };
    let ev = schur.complex_eigenvalues();
    let mut out: Vec<Complex64> = ev.iter().map(|z| Complex64::new(z.re, z.im)).collect();
    if out.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(CoreError::NoConvergence {
            msg: "eigenvalue iteration did not converge".into(),
        });
    }
    sort_roots(&mut out);
    Ok(out)
}

/// Deterministic order for roots: by modulus, then imaginary part descending.
pub fn sort_roots(v: &mut [Complex64]) {
    v.sort_by(|x, y| {
        let (nx, ny) = (x.norm(), y.norm());
        let scale = nx.max(ny).max(1e-300);
        if (nx - ny).abs() > 1e-9 * scale {
            nx.partial_cmp(&ny).unwrap()
        } else {
            y.im.partial_cmp(&x.im)
                .unwrap()
                .then(y.re.partial_cmp(&x.re).unwrap())
        }
    });
}

/// Roots of a real polynomial (ascending coefficients), by companion eigenvalues
/// polished with Newton steps.
pub fn poly_roots(p: &Poly) -> CoreResult<Vec<Complex64>> {
    let p = p.clone().trim();
    let n = p.degree();
    if n == 0 {
        return Ok(vec![]);
    }
    let c = p.coeffs();
    let lead = c[n];
    let mut comp = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        comp[(0, j)] = -c[n - 1 - j] / lead;
    }
    for i in 1..n {
        comp[(i, i - 1)] = 1.0;
    }
    let mut roots = eigenvalues(&comp)?;
    let dp = p.derivative();
    for z in roots.iter_mut() {
        for _ in 0..3 {
            let f = p.eval_complex(*z);
            let df = dp.eval_complex(*z);
            if df.norm() == 0.0 {
                break;
            }
            let step = f / df;
            let cand = *z - step;
            if p.eval_complex(cand).norm() < f.norm() {
                *z = cand;
            } else {
                break;
            }
        }
    }
    sort_roots(&mut roots);
    Ok(roots)
}

/// Inverse of a small complex matrix (row-major, n x n) by nalgebra's LU with partial
/// pivoting; None when it is exactly singular or the inverse is not finite.
pub fn complex_inverse(n: usize, a: &[Complex64]) -> Option<Vec<Complex64>> {
    let m = DMatrix::<Complex64>::from_row_slice(n, n, a);
    let inv = m.lu().try_inverse()?;
    let mut out = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            out.push(inv[(i, j)]);
        }
    }
    out.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(out)
}

/// Brent's method for a root of `f` in `[a, b]` with `f(a) f(b) <= 0`.
pub fn brent<F: FnMut(f64) -> CoreResult<f64>>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    max_iter: usize,
) -> CoreResult<f64> {
    let mut fa = f(a)?;
    let mut fb = f(b)?;
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(CoreError::NoConvergence {
            msg: "root not bracketed".into(),
        });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Err(CoreError::NoConvergence {
        msg: format!("Brent's method did not converge in {max_iter} iterations"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_known_polynomial() {
        // (s + 1)(s^2 + 2s + 5) = s^3 + 3s^2 + 7s + 5
        let p = Poly::new(vec![5.0, 7.0, 3.0, 1.0]);
        let r = poly_roots(&p).unwrap();
        assert_eq!(r.len(), 3);
        assert!((r[0] - Complex64::new(-1.0, 0.0)).norm() < 1e-12);
        assert!((r[1] - Complex64::new(-1.0, 2.0)).norm() < 1e-12);
        assert!((r[2] - Complex64::new(-1.0, -2.0)).norm() < 1e-12);
    }

    #[test]
    fn brent_finds_cubic_root() {
        let r = brent(|x| Ok(x * x * x - 2.0), 0.0, 2.0, 1e-14, 100).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-13);
        assert!(brent(|x| Ok(x * x + 1.0), 0.0, 2.0, 1e-14, 100).is_err());
    }

    #[test]
    fn complex_inverse_is_an_inverse() {
        let n = 3;
        let a: Vec<Complex64> = (0..9)
            .map(|i| {
                Complex64::new(
                    (i as f64).sin() + 2.0 * ((i % 4 == 0) as i32 as f64),
                    (i as f64).cos(),
                )
            })
            .collect();
        let b = complex_inverse(n, &a).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let mut acc = Complex64::new(0.0, 0.0);
                for k in 0..3 {
                    acc += a[i * 3 + k] * b[k * 3 + j];
                }
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((acc - Complex64::new(want, 0.0)).norm() < 1e-12);
            }
        }
        let z = vec![Complex64::new(0.0, 0.0); 4];
        assert!(complex_inverse(2, &z).is_none());
    }

    #[test]
    fn singular_inverse_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(inverse("A0", &a).is_err());
        let b = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 3.0]);
        assert!(inverse("A0", &b).is_ok());
    }
}

#[cfg(test)]
mod bounded_tests {
    use super::*;

    #[test]
    fn an_eigenvalue_iteration_that_cannot_split_ends_with_an_error() {
        // a 70 x 70 matrix of period-23 entries on which the unbounded QR iteration
        // of `complex_eigenvalues` never ends: bounded, it returns an error
        let n = 70usize;
        let a = DMatrix::from_fn(n, n, |i, j| {
            let v = (((i * n + j) * 7919 + 1) % 23) as f64 / 23.0 - 0.5;
            0.2 * v - if i == j { 8.0 } else { 0.0 }
        });
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || tx.send(eigenvalues(&a)).ok());
        let got = rx
            .recv_timeout(std::time::Duration::from_secs(60))
            .expect("the eigenvalue iteration did not end within 60 s");
        assert!(
            matches!(got, Err(CoreError::NoConvergence { .. })),
            "{got:?}"
        );
    }
}
