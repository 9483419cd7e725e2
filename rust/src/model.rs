//! The wing model `M(s, v) q = f + delta` with
//! `M(s, v) = A0 s^2 + (A1 + v B) s + (A2 + v^2 C)` (Frazer, Duncan & Collar form).

use crate::error::{check_finite, CoreError, CoreResult};
use crate::linalg::{brent, complex_solve, eigenvalues, inverse, poly_roots, to_dmatrix};
use crate::poly::{Poly, PolyMatrix, MAX_DET_SIZE};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// A real state-space realisation `x' = A x + B u, y = C x + D u` (row-major).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    pub n: usize,
    pub inputs: usize,
    pub outputs: usize,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub d: Vec<f64>,
}

/// Result of a search for the speed at which a stability boundary is crossed.
#[derive(Debug, Clone, PartialEq)]
pub enum Crossing {
    /// Crossed at `speed`; `frequency` is the imaginary part of the crossing pole (rad/s).
    Found { speed: f64, frequency: f64 },
    /// No crossing below the searched limit; the reason says why.
    NotFound { reason: String },
}

/// The m-degree-of-freedom wing model.
#[derive(Debug, Clone)]
pub struct WingModel {
    m: usize,
    a0: DMatrix<f64>,
    a1: DMatrix<f64>,
    a2: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    a0_inv: DMatrix<f64>,
}

fn check_speed(v: f64) -> CoreResult<()> {
    if !v.is_finite() {
        return Err(CoreError::invalid(
            "v",
            format!("air speed must be finite, got {v}"),
        ));
    }
    if v < 0.0 {
        return Err(CoreError::invalid(
            "v",
            format!("air speed must be >= 0, got {v}"),
        ));
    }
    Ok(())
}

impl WingModel {
    /// Build from row-major m x m matrices: inertia `a0`, structural damping `a1`,
    /// structural stiffness `a2`, aerodynamic damping `b`, aerodynamic stiffness `c`.
    pub fn new(
        m: usize,
        a0: &[f64],
        a1: &[f64],
        a2: &[f64],
        b: &[f64],
        c: &[f64],
    ) -> CoreResult<Self> {
        if m == 0 {
            return Err(CoreError::invalid("A0", "matrices must be at least 1 x 1"));
        }
        if m > MAX_DET_SIZE {
            return Err(CoreError::invalid(
                "A0",
                format!("at most {MAX_DET_SIZE} degrees of freedom are supported, got {m}"),
            ));
        }
        for (name, x) in [("A0", a0), ("A1", a1), ("A2", a2), ("B", b), ("C", c)] {
            if x.len() != m * m {
                return Err(CoreError::invalid(
                    name,
                    format!("expected {m} x {m} = {} entries, got {}", m * m, x.len()),
                ));
            }
            check_finite(name, x)?;
        }
        let a0m = to_dmatrix(m, m, a0);
        let a0_inv = inverse("inertia matrix A0", &a0m)?;
        Ok(WingModel {
            m,
            a0: a0m,
            a1: to_dmatrix(m, m, a1),
            a2: to_dmatrix(m, m, a2),
            b: to_dmatrix(m, m, b),
            c: to_dmatrix(m, m, c),
            a0_inv,
        })
    }

    pub fn size(&self) -> usize {
        self.m
    }

    /// Damping `A1 + v B` and stiffness `A2 + v^2 C` at speed v.
    pub fn damping_stiffness(&self, v: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        (&self.a1 + &self.b * v, &self.a2 + &self.c * (v * v))
    }

    /// The impedance polynomial matrix M(s, v).
    pub fn impedance(&self, v: f64) -> CoreResult<PolyMatrix> {
        check_speed(v)?;
        let (d, k) = self.damping_stiffness(v);
        let m = self.m;
        let mut e = Vec::with_capacity(m * m);
        for i in 0..m {
            for j in 0..m {
                e.push(Poly::quadratic(k[(i, j)], d[(i, j)], self.a0[(i, j)]));
            }
        }
        PolyMatrix::new(m, e)
    }

    /// Characteristic polynomial Delta(s, v) = det M(s, v) (degree 2m).
    pub fn determinant(&self, v: f64) -> CoreResult<Poly> {
        let mut d = self.impedance(v)?.det()?;
        let want = 2 * self.m + 1;
        let c = d.padded(want);
        d = Poly::new(c);
        Ok(d)
    }

    /// adj M(s, v), optionally truncated to terms of power <= `degree`.
    pub fn numerator(&self, v: f64, degree: Option<usize>) -> CoreResult<PolyMatrix> {
        let adj = self.impedance(v)?.adjugate()?;
        Ok(match degree {
            Some(d) => adj.truncate(d),
            None => adj,
        })
    }

    /// Full numerator degree 2(m - 1).
    pub fn full_numerator_degree(&self) -> usize {
        2 * (self.m - 1)
    }

    /// The 2m x 2m first-order state matrix [[0, I], [-A0^-1 K, -A0^-1 D]].
    pub fn state_matrix(&self, v: f64) -> CoreResult<DMatrix<f64>> {
        check_speed(v)?;
        let m = self.m;
        let (d, k) = self.damping_stiffness(v);
        let mk = &self.a0_inv * k;
        let md = &self.a0_inv * d;
        let mut a = DMatrix::<f64>::zeros(2 * m, 2 * m);
        for i in 0..m {
            a[(i, m + i)] = 1.0;
            for j in 0..m {
                a[(m + i, j)] = -mk[(i, j)];
                a[(m + i, m + j)] = -md[(i, j)];
            }
        }
        Ok(a)
    }

    /// Open-loop poles: the 2m eigenvalues of the state matrix.
    pub fn poles(&self, v: f64) -> CoreResult<Vec<Complex64>> {
        eigenvalues(&self.state_matrix(v)?)
    }

    /// Second-order realisation: x = [q; q'], input f (m), output q (m).
    pub fn state_space_full(&self, v: f64) -> CoreResult<StateSpace> {
        let m = self.m;
        let a = self.state_matrix(v)?;
        let mut bm = DMatrix::<f64>::zeros(2 * m, m);
        let mut cm = DMatrix::<f64>::zeros(m, 2 * m);
        for i in 0..m {
            cm[(i, i)] = 1.0;
            for j in 0..m {
                bm[(m + i, j)] = self.a0_inv[(i, j)];
            }
        }
        Ok(StateSpace {
            n: 2 * m,
            inputs: m,
            outputs: m,
            a: crate::linalg::to_row_major(&a),
            b: crate::linalg::to_row_major(&bm),
            c: crate::linalg::to_row_major(&cm),
            d: vec![0.0; m * m],
        })
    }

    /// Block controller-form realisation of N_d(s) / Delta(s), where N_d is
    /// adj M truncated to degree `degree` (< 2m): 2m blocks of m states,
    /// block k holding s^k xi scaled by w0^-(k - 2m + 1), w0 = |Delta(0)/det A0|^(1/2m).
    pub fn state_space_truncated(&self, v: f64, degree: usize) -> CoreResult<StateSpace> {
        let m = self.m;
        let nb = 2 * m;
        if degree >= nb {
            return Err(CoreError::invalid(
                "numerator_degree",
                format!("must be < 2m = {nb} for a proper realisation, got {degree}"),
            ));
        }
        let num = self.numerator(v, Some(degree))?;
        let den = self.determinant(v)?;
        let lead = den.coeff(nb);
        if lead == 0.0 || !lead.is_finite() {
            return Err(CoreError::singular("inertia matrix A0", "det(A0) is zero"));
        }
        // Frequency scaling z~_k = s^k xi / w0^(k - nb + 1) with w0 = |a_0|^(1/nb)
        // balances the companion matrix (its entries become O(w0)); B stays I.
        let a0n = (den.coeff(0) / lead).abs();
        let w0 = if a0n > 0.0 && a0n.is_finite() {
            a0n.powf(1.0 / nb as f64)
        } else {
            1.0
        };
        let n = nb * m;
        let mut a = vec![0.0; n * n];
        for blk in 0..nb - 1 {
            for i in 0..m {
                a[(blk * m + i) * n + (blk + 1) * m + i] = w0;
            }
        }
        for blk in 0..nb {
            let ak = den.coeff(blk) / lead * w0.powi(blk as i32 - nb as i32 + 1);
            for i in 0..m {
                a[((nb - 1) * m + i) * n + blk * m + i] = -ak;
            }
        }
        let mut b = vec![0.0; n * m];
        for i in 0..m {
            b[((nb - 1) * m + i) * m + i] = 1.0;
        }
        let mut c = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..m {
                let p = num.get(i, j);
                for k in 0..nb {
                    c[i * n + k * m + j] = p.coeff(k) / lead * w0.powi(k as i32 - nb as i32 + 1);
                }
            }
        }
        Ok(StateSpace {
            n,
            inputs: m,
            outputs: m,
            a,
            b,
            c,
            d: vec![0.0; m * m],
        })
    }

    /// G(s) = M(s, v)^-1 at each complex point, returned row-major per point.
    pub fn eval_full(&self, v: f64, s: &[Complex64]) -> CoreResult<Vec<Complex64>> {
        let imp = self.impedance(v)?;
        let m = self.m;
        let mut out = vec![Complex64::new(0.0, 0.0); s.len() * m * m];
        for (idx, &z) in s.iter().enumerate() {
            let mut a = imp.eval_complex(z);
            let blk = &mut out[idx * m * m..(idx + 1) * m * m];
            for i in 0..m {
                blk[i * m + i] = Complex64::new(1.0, 0.0);
            }
            if complex_solve(m, &mut a, blk, m).is_none() {
                return Err(CoreError::singular(
                    "M(s, v)",
                    format!("M(s) is singular at s = {z} (a pole of G)"),
                ));
            }
        }
        Ok(out)
    }

    /// Divergence speed: the lowest v in (0, v_max] where det(A2 + v^2 C) = 0.
    pub fn divergence_speed(&self, v_max: f64) -> CoreResult<Crossing> {
        check_vmax(v_max)?;
        let m = self.m;
        // det(A2 + w C) as a polynomial in w = v^2.
        let mut e = Vec::with_capacity(m * m);
        for i in 0..m {
            for j in 0..m {
                e.push(Poly::new(vec![self.a2[(i, j)], self.c[(i, j)]]));
            }
        }
        let p = PolyMatrix::new(m, e)?.det()?;
        let p0 = p.coeff(0);
        if p0 == 0.0 {
            return Ok(Crossing::Found {
                speed: 0.0,
                frequency: 0.0,
            });
        }
        let roots = poly_roots(&p)?;
        let mut best: Option<f64> = None;
        for r in roots {
            let tol = 1e-9 * r.norm().max(1.0);
            if r.im.abs() <= tol && r.re > 0.0 {
                // Polish the real root with Brent on a small bracket if a sign change exists.
                let w = r.re;
                let (lo, hi) = (w * (1.0 - 1e-6), w * (1.0 + 1e-6));
                let wr = if p.eval(lo).signum() != p.eval(hi).signum() {
                    brent(|x| Ok(p.eval(x)), lo, hi, 1e-15 * w, 200).unwrap_or(w)
                } else {
                    w
                };
                let v = wr.sqrt();
                if v <= v_max && best.is_none_or(|b| v < b) {
                    best = Some(v);
                }
            }
        }
        Ok(match best {
            Some(v) => Crossing::Found { speed: v, frequency: 0.0 },
            None => Crossing::NotFound {
                reason: format!("det(A2 + v^2 C) has no zero for 0 < v <= {v_max}; the stiffness stays non-singular"),
            },
        })
    }

    /// Flutter speed: the lowest v in [0, v_max] at which an oscillatory pole
    /// pair crosses into the right half plane. Found by scanning `scan` steps
    /// for a sign change of the largest real part among complex poles, then
    /// Brent's method to relative tolerance `rtol`.
    pub fn flutter_speed(&self, v_max: f64, scan: usize, rtol: f64) -> CoreResult<Crossing> {
        check_vmax(v_max)?;
        if scan < 2 {
            return Err(CoreError::invalid("scan", "need at least 2 scan intervals"));
        }
        let g = |v: f64| -> CoreResult<(f64, f64)> { max_oscillatory_real(&self.poles(v)?) };
        let (g0, w0) = g(0.0)?;
        if g0 >= 0.0 && w0 > 0.0 {
            return Ok(Crossing::NotFound {
                reason: format!(
                    "an oscillatory pole pair is already unstable at v = 0 (real part {g0:.6e})"
                ),
            });
        }
        let mut v_prev = 0.0;
        let mut g_prev = g0;
        for k in 1..=scan {
            let v = v_max * k as f64 / scan as f64;
            let (gv, _) = g(v)?;
            if g_prev < 0.0 && gv >= 0.0 {
                let root = if g_prev.is_finite() {
                    brent(|x| Ok(g(x)?.0), v_prev, v, rtol * v, 300)?
                } else {
                    // No oscillatory pole at v_prev (-inf): a pair appears already unstable inside
                    // the interval. g is discontinuous there, so bisect on its sign.
                    let (mut lo, mut hi) = (v_prev, v);
                    while hi - lo > rtol * hi {
                        let mid = 0.5 * (lo + hi);
                        if g(mid)?.0 >= 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    hi
                };
                let (_, w) = g(root)?;
                return Ok(Crossing::Found {
                    speed: root,
                    frequency: w,
                });
            }
            v_prev = v;
            g_prev = gv;
        }
        Ok(Crossing::NotFound {
            reason: format!(
                "all oscillatory poles stay in the left half plane for 0 <= v <= {v_max}"
            ),
        })
    }
}

fn check_vmax(v_max: f64) -> CoreResult<()> {
    if !(v_max.is_finite() && v_max > 0.0) {
        return Err(CoreError::invalid(
            "v_max",
            format!("must be finite and > 0, got {v_max}"),
        ));
    }
    Ok(())
}

/// Largest real part among poles with positive imaginary part, and that
/// pole's imaginary part; (-inf, 0) when every pole is real.
pub fn max_oscillatory_real(poles: &[Complex64]) -> CoreResult<(f64, f64)> {
    let scale = poles.iter().map(|z| z.norm()).fold(1.0, f64::max);
    let mut best = (f64::NEG_INFINITY, 0.0);
    for z in poles {
        if z.im > 1e-9 * scale && z.re > best.0 {
            best = (z.re, z.im);
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn frazer() -> WingModel {
        WingModel::new(
            2,
            &[5.443, 2.907, 2.907, 4.743],
            &[29.0, -9.0, -9.0, 9.0],
            &[2502.7, -614.7, -614.7, 1487.7],
            &[0.4466, 0.9076, -0.3456, 0.8064],
            &[-0.633, 0.633, -0.144, 0.144],
        )
        .unwrap()
    }

    #[test]
    fn determinant_constant_term_is_det_a2() {
        let w = frazer();
        let d = w.determinant(0.0).unwrap();
        // det(A2) = 2502.7 * 1487.7 - 614.7^2 (analytic)
        assert!((d.coeff(0) - (2502.7 * 1487.7 - 614.7 * 614.7)).abs() < 1e-6);
        // leading coefficient det(A0)
        assert!((d.coeff(4) - (5.443 * 4.743 - 2.907 * 2.907)).abs() < 1e-12);
    }

    #[test]
    fn poles_are_roots_of_determinant() {
        let w = frazer();
        for v in [0.0, 10.0, 20.0] {
            let d = w.determinant(v).unwrap();
            for p in w.poles(v).unwrap() {
                let scale = d
                    .coeffs()
                    .iter()
                    .enumerate()
                    .map(|(k, c)| c.abs() * p.norm().powi(k as i32))
                    .sum::<f64>();
                assert!(d.eval_complex(p).norm() < 1e-10 * scale);
            }
        }
    }

    #[test]
    fn full_state_space_inverts_impedance() {
        let w = frazer();
        let ss = w.state_space_full(5.0).unwrap();
        assert_eq!(ss.n, 4);
        let s = [Complex64::new(0.3, 7.0)];
        let g = w.eval_full(5.0, &s).unwrap();
        // M(s) G(s) = I
        let imp = w.impedance(5.0).unwrap().eval_complex(s[0]);
        for i in 0..2 {
            for j in 0..2 {
                let acc: Complex64 = (0..2).map(|k| imp[i * 2 + k] * g[k * 2 + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((acc - Complex64::new(want, 0.0)).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn divergence_speed_of_frazer_model_is_analytic() {
        // det(A2 + v^2 C) is linear in v^2 because C has rank one.
        let w = frazer();
        let det_a2: f64 = 2502.7 * 1487.7 - 614.7 * 614.7;
        let slope = 2502.7 * 0.144 + (-0.633) * 1487.7 - (-614.7 * -0.144 + 0.633 * -614.7);
        let want = (-det_a2 / slope).sqrt();
        match w.divergence_speed(500.0).unwrap() {
            Crossing::Found { speed, .. } => assert!((speed - want).abs() < 1e-9 * want),
            other => panic!("unexpected {other:?}"),
        }
        assert!(matches!(
            w.divergence_speed(50.0).unwrap(),
            Crossing::NotFound { .. }
        ));
    }

    #[test]
    fn flutter_speed_has_pole_on_axis() {
        let w = frazer();
        match w.flutter_speed(200.0, 400, 1e-12).unwrap() {
            Crossing::Found { speed, frequency } => {
                let (g, wf) = max_oscillatory_real(&w.poles(speed).unwrap()).unwrap();
                assert!(g.abs() < 1e-8);
                assert!((wf - frequency).abs() < 1e-9);
                assert!(speed > 60.0 && speed < 75.0);
            }
            other => panic!("unexpected {other:?}"),
        }
    }

    #[test]
    fn bad_inputs_are_refused() {
        let z = [0.0; 4];
        let one = [1.0, 0.0, 0.0, 1.0];
        assert!(WingModel::new(2, &z, &one, &one, &one, &one).is_err()); // singular A0
        assert!(WingModel::new(2, &one, &[1.0, f64::NAN, 0.0, 1.0], &one, &one, &one).is_err());
        assert!(WingModel::new(2, &one, &one[..3], &one, &one, &one).is_err());
        let w = frazer();
        assert!(w.impedance(-1.0).is_err());
        assert!(w.poles(f64::INFINITY).is_err());
        assert!(w.flutter_speed(0.0, 10, 1e-9).is_err());
    }
}
