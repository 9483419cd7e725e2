"""Polynomial matrices (Rust core) against numpy polynomial arithmetic."""

from __future__ import annotations

import numpy as np
import pytest

from wingrs.poly import PolyMatrix, poly_to_str


def rand_pm(m: int, L: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(m, m, L))


POINTS = np.array([0.3 + 0.1j, -1.2 + 2j, 2.5j, 0.7, -0.4 - 0.9j])


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_det_matches_numpy_det_pointwise(m):
    c = rand_pm(m, 3, m)
    P = PolyMatrix(c)
    d = P.det()
    assert d.size == 2 * m + 1
    for s in POINTS:
        Ms = np.array([[np.polyval(c[i, j], s) for j in range(m)] for i in range(m)])
        # independent: numpy LU determinant of the evaluated matrix
        assert np.polyval(d, s) == pytest.approx(np.linalg.det(Ms), rel=1e-11, abs=1e-11)


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_adjugate_times_matrix_is_det_identity(m):
    c = rand_pm(m, 3, 10 + m)
    P = PolyMatrix(c)
    adj = P.adjugate()
    d = P.det()
    for prod in (adj @ P, P @ adj):
        for i in range(m):
            for j in range(m):
                want = d if i == j else np.zeros(1)
                got = np.trim_zeros(prod.coeffs[i, j], "f") if np.any(prod.coeffs[i, j]) else np.zeros(1)
                L = max(got.size, want.size)
                g = np.pad(got, (L - got.size, 0))
                w = np.pad(want, (L - want.size, 0))
                assert np.allclose(g, w, rtol=1e-11, atol=1e-10 * np.abs(d).max())


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_adjugate_is_det_times_inverse(m):
    c = rand_pm(m, 3, 20 + m)
    P = PolyMatrix(c)
    adj = P.adjugate()(POINTS)
    for k, s in enumerate(POINTS):
        Ms = np.array([[np.polyval(c[i, j], s) for j in range(m)] for i in range(m)])
        want = np.linalg.det(Ms) * np.linalg.inv(Ms)
        assert np.allclose(adj[k], want, rtol=1e-10, atol=1e-12)


def test_matmul_add_derivative_match_numpy():
    a, b = rand_pm(3, 2, 1), rand_pm(3, 3, 2)
    A, B = PolyMatrix(a), PolyMatrix(b)
    C = (A @ B).coeffs
    for i in range(3):
        for j in range(3):
            want = sum(np.polymul(a[i, k], b[k, j]) for k in range(3))
            assert np.allclose(C[i, j][-want.size:], want, rtol=1e-13, atol=1e-13)
    S = (A + B).coeffs
    assert np.allclose(S[:, :, -2:], a + b[:, :, -2:]) and np.allclose(S[:, :, 0], b[:, :, 0])
    D = B.derivative().coeffs
    for i in range(3):
        for j in range(3):
            assert np.allclose(D[i, j], np.polyder(b[i, j]))


def test_horner_evaluation_matches_polyval():
    c = rand_pm(2, 5, 7)
    P = PolyMatrix(c)
    vals = P(POINTS)
    for k, s in enumerate(POINTS):
        assert np.allclose(vals[k], [[np.polyval(c[i, j], s) for j in range(2)] for i in range(2)],
                           rtol=1e-14, atol=1e-14)


def test_truncate_keeps_low_powers():
    c = rand_pm(2, 3, 3)
    T = PolyMatrix(c).truncate(1).coeffs
    assert T.shape == (2, 2, 2) and np.array_equal(T, c[:, :, 1:])


def test_poly_to_str():
    assert poly_to_str(np.array([1.0, -2.0, 0.0, 3.5])) == "s^3 - 2 s^2 + 3.5"
    assert poly_to_str(np.array([-1.0, 0.0])) == "-s"
    assert poly_to_str(np.zeros(3)) == "0"
