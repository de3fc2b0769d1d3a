"""Neighbour search agrees with brute force, with and without periodic axes."""
import numpy as np
import pytest

from sphkit.kernels import CUBIC_SPLINE, w_and_f
from sphkit.neighbors import Grid, NeighborList


def brute_force(x, lo, hi, periodic, radius):
    d = x[:, None, :] - x[None, :, :]
    length = np.asarray(hi) - np.asarray(lo)
    for a, p in enumerate(periodic):
        if p:
            d[..., a] -= length[a] * np.round(d[..., a] / length[a])
    r = np.linalg.norm(d, axis=-1)
    np.fill_diagonal(r, np.inf)
    return [set(np.nonzero(r[i] < radius)[0]) for i in range(len(x))], r


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("periodic", [False, True])
def test_pairs_match_brute_force(dim, periodic):
    rng = np.random.default_rng(dim + 10 * periodic)
    n = {1: 200, 2: 600, 3: 900}[dim]
    lo, hi = np.zeros(dim), np.ones(dim)
    x = rng.random((n, dim))
    h = 0.06
    per = [periodic] * dim
    nl = NeighborList(dim, CUBIC_SPLINE, h, Grid.for_domain(lo, hi, per, 2 * h))
    nl.build(x)
    expected, r = brute_force(x, lo, hi, per, 2 * h)
    for i in range(n):
        got = nl.neighbors_of(i)
        assert len(got) == len(set(got))
        assert set(got) == expected[i]
        k0 = nl.offsets[i]
        for k, j in enumerate(got):
            assert nl.r[k0 + k] == pytest.approx(r[i, j], rel=1e-12)
            w, f = w_and_f(r[i, j], CUBIC_SPLINE, dim, h)
            assert nl.w[k0 + k] == pytest.approx(w, rel=1e-12)


def test_periodic_pairs_cross_the_boundary():
    x = np.array([[0.01, 0.5], [0.99, 0.5]])
    nl = NeighborList(2, CUBIC_SPLINE, 0.05, Grid.for_domain([0, 0], [1, 1], [True, False], 0.1))
    nl.build(x)
    assert list(nl.neighbors_of(0)) == [1]
    assert nl.rij[nl.offsets[0], 0] == pytest.approx(0.02)


def test_skin_refresh_matches_fresh_build():
    """Reused pairs with refreshed geometry give the same kernel sums as a new search."""
    rng = np.random.default_rng(3)
    x = rng.random((500, 2))
    h = 0.04
    grid = Grid.for_domain([0, 0], [1, 1], [True, True], 2.4 * h)
    skinned = NeighborList(2, CUBIC_SPLINE, h, grid, skin=0.4 * h)
    skinned.build(x)
    x2 = x + rng.normal(0, 0.05 * h, x.shape)  # below half the skin: pairs are reused
    skinned.update(x2)
    assert skinned.builds == 1 and skinned.refreshes == 1
    fresh = NeighborList(2, CUBIC_SPLINE, h, Grid.for_domain([0, 0], [1, 1], [True, True], 2 * h))
    fresh.build(x2)
    for i in range(500):
        a = slice(skinned.offsets[i], skinned.offsets[i + 1])
        b = slice(fresh.offsets[i], fresh.offsets[i + 1])
        assert skinned.w[a].sum() == pytest.approx(fresh.w[b].sum(), rel=1e-12, abs=1e-12)
        assert np.allclose((skinned.f[a, None] * skinned.rij[a]).sum(0),
                           (fresh.f[b, None] * fresh.rij[b]).sum(0), atol=1e-9)
    skinned.update(x2 + 0.3 * h)  # a uniform move past half the skin forces a rebuild
    assert skinned.builds == 2


def test_short_periodic_axis_is_refused():
    with pytest.raises(ValueError, match="periodic axis 0"):
        Grid.for_domain([0, 0], [0.1, 1], [True, False], 0.05)
