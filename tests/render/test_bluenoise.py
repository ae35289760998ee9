"""Tests for playground.render.bluenoise: rank structure, spectrum, spacing, N-rooks, caching.

The references are computed here independently of the module: the spectrum
straight from ``np.fft``, distances by brute force on the torus, and white noise
from a fixed-seed ``np.random`` generator, rank-normalised exactly like the
textures so that only the *arrangement* of the values differs.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from playground.render import bluenoise
from playground.render.bluenoise import blue_noise_textures, n_rooks, radial_power_spectrum, void_and_cluster

SIZE = 64


def rank_normalise(values: np.ndarray) -> np.ndarray:
    """Replace each value by (rank + 0.5) / count, as the textures are."""
    flat = values.ravel()
    ranks = np.empty(flat.size, dtype=np.int64)
    ranks[np.argsort(flat, kind="stable")] = np.arange(flat.size)
    return ((ranks + 0.5) / flat.size).reshape(values.shape)


def low_frequency_fraction(image: np.ndarray) -> float:
    """Share of the non-DC power at radius < size/8 cycles per image."""
    size = image.shape[0]
    power = np.abs(np.fft.fft2(image - image.mean())) ** 2
    f = np.fft.fftfreq(size) * size
    radius = np.hypot(f[:, None], f[None, :])
    return float(power[(radius > 0) & (radius < size / 8)].sum() / power.sum())


def nearest_neighbour_distances(mask: np.ndarray) -> np.ndarray:
    """Toroidal distance from each set pixel to the nearest other set pixel."""
    size = mask.shape[0]
    ys, xs = np.nonzero(mask)
    dy = np.abs(ys[:, None] - ys[None, :])
    dx = np.abs(xs[:, None] - xs[None, :])
    dy = np.minimum(dy, size - dy)
    dx = np.minimum(dx, size - dx)
    d = np.hypot(dx, dy).astype(np.float64)
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


@pytest.fixture(scope="module")
def textures() -> np.ndarray:
    # Built directly, not through blue_noise_textures, so the tests never write
    # into the user's real cache directory.
    return np.stack([void_and_cluster(SIZE, seed=i) for i in range(3)])


@pytest.fixture(scope="module")
def white() -> np.ndarray:
    return rank_normalise(np.random.default_rng(12345).random((SIZE, SIZE)))


# --- values -----------------------------------------------------------------


def test_values_are_each_rank_once(textures):
    n = SIZE * SIZE
    expected = ((np.arange(n) + 0.5) / n).astype(np.float32)
    for tex in textures:
        assert tex.dtype == np.float32
        assert tex.shape == (SIZE, SIZE)
        assert np.all((tex >= 0.0) & (tex < 1.0))
        np.testing.assert_array_equal(np.sort(tex.ravel()), expected)
        # Uniform histogram, exactly: 64 bins of 64 values each.
        hist, _ = np.histogram(tex, bins=64, range=(0.0, 1.0))
        assert np.all(hist == n // 64)


def test_threshold_half_selects_half(textures):
    for tex in textures:
        assert int((tex < 0.5).sum()) == SIZE * SIZE // 2
        assert int((tex < 0.1).sum()) == round(0.1 * SIZE * SIZE)


# --- spectrum ---------------------------------------------------------------


def test_low_frequency_power_far_below_white_noise(textures, white):
    white_fraction = low_frequency_fraction(white)
    # White noise puts about its area share (pi/64 ~ 5 %) below size/8.
    assert 0.02 < white_fraction < 0.09
    for tex in textures:
        ratio = low_frequency_fraction(tex) / white_fraction
        # Measured: 0.0002 for seeds 0, 1 and 2 (white noise seed 12345),
        # i.e. blue noise has ~5000x less low-frequency power.
        assert ratio < 0.25
        assert ratio < 0.01


@pytest.mark.parametrize("level", [0.05, 0.1, 0.25, 0.5, 0.75, 0.9])
def test_every_threshold_level_is_blue(textures, white, level):
    # A dither array must be blue at every level, not just as a whole: this
    # catches a phase that orders its ranks badly.
    white_fraction = low_frequency_fraction((white < level).astype(np.float64))
    for tex in textures:
        ratio = low_frequency_fraction((tex < level).astype(np.float64)) / white_fraction
        # Measured 0.011-0.106 (worst at the sparse 5 % level).
        assert ratio < 0.25


def test_radial_power_spectrum_matches_plane_waves():
    size = 32
    y, x = np.mgrid[0:size, 0:size]
    # (3, 4) cycles per image has radius exactly 5.
    wave = np.cos(2 * np.pi * (3 * y + 4 * x) / size) + 7.0  # the offset is DC
    freqs, power = radial_power_spectrum(wave)
    assert freqs[0] == 1.0
    assert np.all(np.diff(freqs) > 0)
    peak = int(np.argmax(power))
    assert freqs[peak] == 5.0
    others = np.delete(power, peak)
    assert np.all(others < 1e-12 * power[peak])
    # Parseval with the documented |F|^2 / N scaling: the bin's mean times the
    # number of frequencies whose radius rounds to 5 is the wave's variance * N.
    f = np.arange(-size // 2, size // 2)
    in_bin = int((np.rint(np.hypot(f[:, None], f[None, :])) == 5).sum())
    assert power[peak] * in_bin == pytest.approx(np.var(wave) * wave.size, rel=1e-9)


def test_radial_power_spectrum_of_white_noise_is_flat_at_its_variance(white):
    freqs, power = radial_power_spectrum(white)
    variance = white.var()
    # Each bin averages many exponential-distributed powers; above radius 4
    # there are enough of them for the mean to sit within 50 % of the variance.
    body = power[(freqs >= 4) & (freqs <= SIZE / 2)]
    assert np.all(np.abs(body / variance - 1.0) < 0.5)
    assert abs(body.mean() / variance - 1.0) < 0.1


def test_radial_power_spectrum_shows_blue_shape(textures):
    for tex in textures:
        freqs, power = radial_power_spectrum(tex)
        low = power[freqs < SIZE / 8].mean()
        high = power[(freqs >= SIZE / 4) & (freqs <= SIZE / 2)].mean()
        assert low < 0.01 * high


def test_radial_power_spectrum_rejects_non_2d():
    with pytest.raises(ValueError):
        radial_power_spectrum(np.zeros(8))


def test_textures_mutually_uncorrelated(textures):
    flat = textures.reshape(len(textures), -1)
    corr = np.corrcoef(flat)
    off_diagonal = corr[~np.eye(len(textures), dtype=bool)]
    # Measured |corr| <= 0.03 at size 64.
    assert np.all(np.abs(off_diagonal) < 0.1)


# --- spacing ----------------------------------------------------------------


def test_sparse_threshold_is_better_spread_than_white(textures, white):
    white_nn_01 = nearest_neighbour_distances(white < 0.1)
    white_nn_005 = nearest_neighbour_distances(white < 0.05)
    for tex in textures:
        nn_01 = nearest_neighbour_distances(tex < 0.1)
        nn_005 = nearest_neighbour_distances(tex < 0.05)
        # The sparsest levels come from phase 1 and are near-Poisson-disk
        # (measured min 5.0 at 2 %; white noise has adjacent pixels).
        assert nearest_neighbour_distances(tex < 0.02).min() >= 4.0
        # At 5 % the minimum spacing itself beats white noise's adjacent pixels
        # (measured 2.83-3.0 vs 1.0).
        assert nn_005.min() > white_nn_005.min()
        assert nn_005.min() >= 2.0
        # At 10 % the exact prototype of the method is selected, which with
        # sigma=1.9 still holds a few adjacent pairs (min distance 1, like white
        # noise), so compare the typical spacing: measured mean 2.3-2.4 vs 1.70,
        # and 7-11 % vs 58 % of the points with a neighbour closer than 1.5.
        assert nn_01.mean() > 1.25 * white_nn_01.mean()
        assert (nn_01 < 1.5).mean() < 0.4 * (white_nn_01 < 1.5).mean()


def test_spacing_respects_the_wrap(textures):
    # A toroidal pattern has no seam: tiling 2x2 and measuring across the
    # joins must not reveal closer pairs than inside one tile on the torus.
    for tex in textures:
        mask = tex < 0.05
        tiled = np.tile(mask, (2, 2))
        ys, xs = np.nonzero(tiled)
        d = np.hypot(ys[:, None] - ys[None, :], xs[:, None] - xs[None, :])
        np.fill_diagonal(d, np.inf)
        assert d.min() == pytest.approx(nearest_neighbour_distances(mask).min())


# --- determinism and cache --------------------------------------------------


def toroidal_energy(pattern: np.ndarray, sigma: float) -> np.ndarray:
    """Ulichney's energy: the pattern filtered by a Gaussian on the torus, here by FFT, with the
    kernel summed over the neighbouring periodic images."""
    size = pattern.shape[0]
    d = np.arange(size)[:, None] + size * np.arange(-2, 3)[None, :]
    g = np.exp(-(d * d) / (2 * sigma * sigma)).sum(axis=1)
    return np.real(np.fft.ifft2(np.fft.fft2(pattern) * np.fft.fft2(np.outer(g, g))))


def test_void_and_cluster_ranks_follow_ulichneys_rule():
    """Each rank is placed by the method's rule: the first ones (the prototype stripped, about
    10 % of the pixels) each the tightest cluster of the pixels ranked at most it; every later
    one the largest void of the pixels ranked below it. Energies by FFT, independently of the module."""
    size, sigma = 16, 1.9
    ranks = np.rint(void_and_cluster(size, sigma=sigma, seed=5).astype(np.float64) * size * size - 0.5).astype(int)
    assert sorted(ranks.ravel()) == list(range(size * size))
    cluster, void = [], []
    for r in range(size * size):
        here = ranks == r
        e = toroidal_energy((ranks <= r).astype(float), sigma)
        cluster.append(e[here][0] >= e[ranks <= r].max() - 1e-9)
        e = toroidal_energy((ranks < r).astype(float), sigma)
        void.append(e[here][0] <= e[ranks >= r].min() + 1e-9)
    prototype = next(r for r, c in enumerate(cluster) if not c)
    # Measured: the first 31 ranks are clusters (the 26 of the prototype, 10 % of 256, and five
    # more that happen to be), all 225 others voids. With the void taken as the first free pixel
    # instead of the emptiest: 228 of the 230 after the prototype are not voids.
    assert 0.05 * size * size < prototype < 0.15 * size * size, prototype
    assert all(void[prototype:]), [r for r in range(prototype, size * size) if not void[r]]
    # and another seed is another arrangement
    assert not np.array_equal(void_and_cluster(size, sigma=sigma, seed=5), void_and_cluster(size, sigma=sigma, seed=6))


def test_void_and_cluster_rejects_bad_arguments():
    with pytest.raises(ValueError):
        void_and_cluster(1)
    with pytest.raises(ValueError):
        void_and_cluster(16, sigma=0.0)


def test_blue_noise_textures_cached(tmp_path, monkeypatch, textures):
    monkeypatch.setenv("CLOUD_PLAYGROUND_CACHE", str(tmp_path))
    first = blue_noise_textures(SIZE, 3)
    assert first.shape == (3, SIZE, SIZE)
    assert first.dtype == np.float32
    # Texture i is void_and_cluster with seed i.
    np.testing.assert_array_equal(first, textures)
    files = list(tmp_path.glob("bluenoise-*.npz"))
    assert len(files) == 1

    # A second call must be served from disk: recomputing would now fail.
    def refuse(*args, **kwargs):
        raise AssertionError("recomputed instead of reading the cache")

    monkeypatch.setattr(bluenoise, "void_and_cluster", refuse)
    second = blue_noise_textures(SIZE, 3)
    np.testing.assert_array_equal(second, first)
    assert second.dtype == np.float32

    # Other parameters are another entry, not a stale read.
    with pytest.raises(AssertionError, match="recomputed"):
        blue_noise_textures(32, 3)


def test_blue_noise_textures_rejects_bad_count():
    with pytest.raises(ValueError):
        blue_noise_textures(16, 0)


# --- N-rooks ----------------------------------------------------------------


@pytest.mark.parametrize("n", range(1, 9))
def test_n_rooks_one_per_row_and_column(n):
    offsets = n_rooks(n)
    assert offsets.shape == (n, 2)
    assert offsets.dtype == np.float32
    assert np.all((offsets >= -0.5) & (offsets < 0.5))
    cells = np.floor((offsets.astype(np.float64) + 0.5) * n).astype(int)
    cols, rows = cells[:, 0], cells[:, 1]
    assert sorted(rows.tolist()) == list(range(n))
    assert sorted(cols.tolist()) == list(range(n))
    # Sample k sits in row k, at the centre of its cell.
    np.testing.assert_array_equal(rows, np.arange(n))
    np.testing.assert_allclose(offsets, (cells + 0.5) / n - 0.5, atol=1e-6)
    np.testing.assert_allclose(offsets.mean(axis=0), 0.0, atol=1e-6)


@pytest.mark.parametrize("n", range(3, 9))
def test_n_rooks_not_a_diagonal(n):
    cols = np.floor((n_rooks(n)[:, 0].astype(np.float64) + 0.5) * n).astype(int)
    assert not np.array_equal(cols, np.arange(n))
    assert not np.array_equal(cols, np.arange(n)[::-1])


def best_rook_spread(n: int) -> float:
    """Brute force: the largest possible minimum toroidal sample distance, in cells."""

    def wrap(d: int) -> int:
        return min(abs(d), n - abs(d))

    best = 0  # squared, in whole cells: plain integers, one loop a pair (np.hypot on scalars took 17 s at n = 8)
    diagonals = (tuple(range(n)), tuple(range(n))[::-1])
    pairs = [(a, b) for a in range(n) for b in range(a + 1, n)]
    for perm in itertools.permutations(range(n)):
        if n >= 3 and perm in diagonals:
            continue
        closest = min(wrap(a - b) ** 2 + wrap(perm[a] - perm[b]) ** 2 for a, b in pairs)
        best = max(best, closest)
    return math.sqrt(best)


@pytest.mark.parametrize("n", range(2, 9))
def test_n_rooks_spread_is_optimal(n):
    optimum = best_rook_spread(n)
    for seed in (0, 1, 2):
        cells = np.floor((n_rooks(n, seed=seed).astype(np.float64) + 0.5) * n).astype(int)
        d = np.abs(cells[:, None, :] - cells[None, :, :])
        d = np.minimum(d, n - d)
        dist = np.hypot(d[..., 0], d[..., 1])
        np.fill_diagonal(dist, np.inf)
        # Measured optimum: sqrt(2) for n <= 4, sqrt(5) for 5-7, sqrt(8) for 8.
        assert dist.min() == pytest.approx(optimum)


def test_n_rooks_single_sample_is_centre():
    np.testing.assert_array_equal(n_rooks(1), np.zeros((1, 2), dtype=np.float32))


@pytest.mark.parametrize("n", [0, 9, -1])
def test_n_rooks_rejects_out_of_range(n):
    with pytest.raises(ValueError):
        n_rooks(n)
