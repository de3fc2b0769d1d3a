"""Kernels: unit integral, consistent gradient, first moment, in 1D/2D/3D."""
import numpy as np
import pytest

from sphkit.kernels import KERNEL_IDS, evaluate, w_and_f

H = 0.7


def _grid(dim: int, n: int):
    s = np.linspace(-2 * H, 2 * H, n)
    d = s[1] - s[0]
    pts = np.stack(np.meshgrid(*([s] * dim), indexing="ij"), axis=-1).reshape(-1, dim)
    return pts, d ** dim


@pytest.mark.parametrize("name", sorted(KERNEL_IDS))
@pytest.mark.parametrize("dim,n", [(1, 4001), (2, 401), (3, 81)])
def test_kernel_integrates_to_one(name, dim, n):
    pts, dv = _grid(dim, n)
    r = np.linalg.norm(pts, axis=1)
    w, _ = evaluate(r, name, dim, H)
    tol = {1: 1e-6, 2: 1e-4, 3: 2e-3}[dim]  # midpoint-rule quadrature error of the grid
    assert abs(w.sum() * dv - 1.0) < tol


@pytest.mark.parametrize("name", sorted(KERNEL_IDS))
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_gradient_matches_finite_difference(name, dim):
    r = np.linspace(0.05, 1.95, 97) * H
    eps = 1e-6 * H
    _, dw = evaluate(r, name, dim, H)
    wp, _ = evaluate(r + eps, name, dim, H)
    wm, _ = evaluate(r - eps, name, dim, H)
    fd = (wp - wm) / (2 * eps)
    assert np.allclose(dw, fd, rtol=1e-5, atol=1e-8 * np.abs(dw).max())
    kind = KERNEL_IDS[name]
    for ri, dwi in zip(r, dw):  # F = W'(r)/r as the hot loops use it
        assert w_and_f(ri, kind, dim, H)[1] == pytest.approx(dwi / ri, rel=1e-12)


@pytest.mark.parametrize("name", sorted(KERNEL_IDS))
@pytest.mark.parametrize("dim,n", [(1, 4001), (2, 401)])
def test_gradient_first_moment(name, dim, n):
    """int x_1 dW/dx_1 dV = -1 for a normalised kernel: the gradient has the right size."""
    pts, dv = _grid(dim, n)
    r = np.linalg.norm(pts, axis=1)
    _, dw = evaluate(r, name, dim, H)
    with np.errstate(invalid="ignore", divide="ignore"):
        dwdx = np.where(r > 0, dw * pts[:, 0] / r, 0.0)
    assert abs((pts[:, 0] * dwdx).sum() * dv + 1.0) < 2e-3


def test_support_is_two_h():
    for name in KERNEL_IDS:
        w, dw = evaluate(np.array([2.0 * H, 2.5 * H]), name, 2, H)
        assert np.all(w == 0) and np.all(dw == 0)


def test_unknown_kernel_named_in_error():
    with pytest.raises(ValueError, match="wendland_c2"):
        evaluate(np.array([0.1]), "gaussian", 2, H)


@pytest.mark.parametrize("kind", [0, 1, 2])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_pair_form_of_the_kernel_matches_to_round_off(kind, dim):
    """The generated loops' kernel (normalisation and 1/h hoisted, fewer divisions) gives
    the reference W and F to 1e-13 of their scale, and zero beyond the support."""
    from sphkit.kernels import sigma, w_and_f, w_and_f_pair
    h = 0.013
    s = sigma(kind, dim, h)
    w_scale = abs(w_and_f(0.0, kind, dim, h)[0])
    f_scale = abs(w_and_f(0.5 * h, kind, dim, h)[1])
    for r in np.linspace(1e-3 * h, 2.2 * h, 301):
        w_ref, f_ref = w_and_f(r, kind, dim, h)
        w, f = w_and_f_pair(r, kind, dim, s, 1.0 / h)
        assert abs(w - w_ref) <= 1e-13 * w_scale and abs(f - f_ref) <= 1e-13 * f_scale * max(1.0, h / r)
        if r >= 2 * h:
            assert w == 0.0 and f == 0.0
