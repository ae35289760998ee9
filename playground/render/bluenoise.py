"""Blue-noise dither textures and sub-pixel sample patterns for the ray marcher.

A ray marcher that takes a few samples per pixel and a few dozen steps per ray
shows banding (every pixel steps at the same depths) and aliasing (every pixel
samples the same spot). Jittering both by random offsets trades that structure
for noise; jittering them by *blue* noise trades it for noise that has almost no
low-frequency energy, which the eye barely sees and which a small blur or the
temporal accumulation removes.

This module makes the data the shaders read:

* :func:`void_and_cluster` builds one tileable blue-noise threshold texture by
  Ulichney's void-and-cluster method;
* :func:`blue_noise_textures` stacks independent ones (``b1``, ``b2`` offset the
  sample inside the pixel, ``b3`` offsets the sample inside each ray segment)
  and caches them on disk, since large ones take a noticeable moment to make;
* :func:`n_rooks` gives N-rooks sub-pixel offsets for ``n`` samples per pixel;
* :func:`radial_power_spectrum` lets a user (and the tests) check that a texture
  really is blue.

Reference: R. Ulichney, "The void-and-cluster method for dither array
generation", Proc. SPIE 1913, 1993.
"""

from __future__ import annotations

import functools
import itertools

import numpy as np

from ..cache import Expect, cached_array

__all__ = [
    "blue_noise_textures",
    "n_rooks",
    "radial_power_spectrum",
    "void_and_cluster",
]

#: Bumped whenever :func:`void_and_cluster` changes its output, so that cached
#: textures made by an older version are never read back.
_VERSION = 1

#: Share of ones in the random starting pattern (Ulichney uses about 10 %).
_INITIAL_DENSITY = 0.1


def _wrapped_gaussian(size: int, sigma: float) -> np.ndarray:
    """Gaussian centred on pixel (0, 0) of a ``size`` x ``size`` torus.

    The periodic images of the kernel are summed so that the filter is exactly
    toroidal even for textures not much larger than the kernel, which keeps the
    texture seamless when tiled.
    """
    d = np.arange(size, dtype=np.float64)
    # Five images cover the kernel for any size >= 2 at sigma up to ~size.
    shifts = np.arange(-2, 3)[:, None] * size
    g1 = np.exp(-((d[None, :] + shifts) ** 2) / (2.0 * sigma * sigma)).sum(axis=0)
    return np.outer(g1, g1)


class _Energy:
    """Toroidal Gaussian filter of a binary pattern, updated point by point.

    Re-filtering the whole pattern after every change would cost O(size^4) per
    texture; adding or subtracting one shifted kernel costs O(size^2). The kernel
    is tiled 2x2 once so that the kernel shifted to any pixel is a plain slice
    (a view, no copy) instead of an ``np.roll``.
    """

    def __init__(self, size: int, sigma: float) -> None:
        self.size = size
        self._tiled = np.tile(_wrapped_gaussian(size, sigma), (2, 2))
        self.field = np.zeros((size, size), dtype=np.float64)

    def _kernel_at(self, y: int, x: int) -> np.ndarray:
        s = self.size
        return self._tiled[s - y : 2 * s - y, s - x : 2 * s - x]

    def add(self, y: int, x: int) -> None:
        self.field += self._kernel_at(y, x)

    def remove(self, y: int, x: int) -> None:
        self.field -= self._kernel_at(y, x)


def _tightest_cluster(pattern: np.ndarray, energy: _Energy) -> tuple[int, int]:
    # The one with the most neighbouring ones: highest energy among the ones.
    flat = np.where(pattern, energy.field, -np.inf).argmax()
    return divmod(int(flat), pattern.shape[1])


def _largest_void(pattern: np.ndarray, energy: _Energy) -> tuple[int, int]:
    # The zero farthest from all ones: lowest energy among the zeros.
    flat = np.where(pattern, np.inf, energy.field).argmin()
    return divmod(int(flat), pattern.shape[1])


def void_and_cluster(size: int = 64, *, sigma: float = 1.9, seed: int = 0) -> np.ndarray:
    """Make a tileable blue-noise threshold texture by Ulichney's void-and-cluster method.

    Parameters
    ----------
    size : int, optional
        Side of the square texture, in pixels (at least 2). The texture tiles
        seamlessly: all distances are measured on a torus.
    sigma : float, optional
        Standard deviation, in pixels, of the Gaussian that measures how
        crowded a neighbourhood is. Ulichney's 1.5 gives slightly grainier
        results; around 1.9 is the usual choice.
    seed : int, optional
        Seed of the random starting pattern. The result is a deterministic
        function of ``(size, sigma, seed)``.

    Returns
    -------
    numpy.ndarray
        ``(size, size)`` float32 array. Each pixel holds ``(rank + 0.5) / size**2``
        where the ranks ``0 .. size**2 - 1`` each occur once, so the values are
        uniformly distributed in ``(0, 1)`` and thresholding at any level ``t``
        selects a well-spread set of about ``t * size**2`` pixels.

    Raises
    ------
    ValueError
        If ``size < 2`` or ``sigma <= 0``.
    """
    size = int(size)
    if size < 2:
        raise ValueError(f"void_and_cluster: size must be at least 2, got {size}")
    if not sigma > 0:
        raise ValueError(f"void_and_cluster: sigma must be positive, got {sigma}")

    n = size * size
    energy = _Energy(size, float(sigma))
    rng = np.random.default_rng(seed)

    # Initial binary pattern: a seeded random ~10 % of the pixels.
    ones = max(1, int(round(_INITIAL_DENSITY * n)))
    pattern = np.zeros((size, size), dtype=bool)
    for flat in rng.choice(n, size=ones, replace=False):
        y, x = divmod(int(flat), size)
        pattern[y, x] = True
        energy.add(y, x)

    # Relax into the prototype: move the tightest cluster into the largest void
    # until the pixel just removed is itself the largest void. The cap only
    # guards against a float-rounding cycle; in practice it converges long before.
    for _ in range(10 * n):
        cy, cx = _tightest_cluster(pattern, energy)
        pattern[cy, cx] = False
        energy.remove(cy, cx)
        vy, vx = _largest_void(pattern, energy)
        pattern[vy, vx] = True
        energy.add(vy, vx)
        if (vy, vx) == (cy, cx):
            break

    ranks = np.empty((size, size), dtype=np.int64)
    prototype = pattern.copy()
    prototype_field = energy.field.copy()

    # Phase 1: strip the prototype down, tightest cluster first, so the ones that
    # survive longest (lowest ranks) are the best-spread subset.
    for rank in range(ones - 1, -1, -1):
        cy, cx = _tightest_cluster(pattern, energy)
        pattern[cy, cx] = False
        energy.remove(cy, cx)
        ranks[cy, cx] = rank

    # Phase 2 (up to half) and phase 3 (the rest): grow from the prototype into
    # the largest void. Ulichney's phase 3 takes the tightest cluster of the
    # *inverted* pattern; the inverted energy is sum(kernel) - energy, so its
    # highest value among the zeros is exactly this pattern's largest void, and
    # one loop serves both phases.
    pattern = prototype
    energy.field = prototype_field
    for rank in range(ones, n):
        vy, vx = _largest_void(pattern, energy)
        pattern[vy, vx] = True
        energy.add(vy, vx)
        ranks[vy, vx] = rank

    return ((ranks + 0.5) / n).astype(np.float32)


def blue_noise_textures(size: int = 64, count: int = 3) -> np.ndarray:
    """Independent blue-noise textures for the shaders, cached on disk.

    Texture ``i`` is ``void_and_cluster(size, seed=i)``. With the default
    ``count=3`` they are ``b1`` and ``b2`` (the sample's offset inside the pixel,
    x and y) and ``b3`` (the sample's offset inside each ray segment). The seeds
    differ, so the textures are mutually nearly uncorrelated and the three
    offsets do not move together.

    Parameters
    ----------
    size : int, optional
        Side of each square texture, in pixels.
    count : int, optional
        Number of textures (at least 1).

    Returns
    -------
    numpy.ndarray
        ``(count, size, size)`` float32 array of threshold values in ``(0, 1)``.

    Raises
    ------
    ValueError
        If ``count < 1`` or ``size < 2``.

    Notes
    -----
    The result is stored under the cache directory of :mod:`playground.cache`
    (``$CLOUD_PLAYGROUND_CACHE`` if set), keyed by size, count, sigma and an
    algorithm version, so later calls load it instead of recomputing it.
    """
    size, count = int(size), int(count)
    if count < 1:
        raise ValueError(f"blue_noise_textures: count must be at least 1, got {count}")
    if size < 2:
        raise ValueError(f"blue_noise_textures: size must be at least 2, got {size}")
    sigma = 1.9

    def compute() -> np.ndarray:
        return np.stack([void_and_cluster(size, sigma=sigma, seed=i) for i in range(count)])

    params = {"size": size, "count": count, "sigma": sigma, "version": _VERSION}
    return cached_array("bluenoise", params, compute, Expect((count, size, size))).astype(np.float32, copy=False)


@functools.lru_cache(maxsize=None)
def _best_rook_permutations(n: int) -> np.ndarray:
    """All column permutations for :func:`n_rooks` that tie for the best spread.

    For ``n <= 8`` there are at most 8! = 40320 permutations, so searching them
    all (vectorised, once per ``n``) is cheaper than a heuristic and is optimal:
    a random search misses the best 8-rooks patterns, which are 16 of 40320.
    """
    perms = np.array(list(itertools.permutations(range(n))), dtype=np.int64).reshape(-1, n)
    rows = np.arange(n)
    if n >= 3:
        # The diagonals put every sample on one line, so x predicts y exactly.
        diagonal = np.all(perms == rows, axis=1) | np.all(perms == rows[::-1], axis=1)
        perms = perms[~diagonal]
    if n >= 2:
        # Distances are measured on the torus because the same pattern repeats
        # in every pixel, so samples of neighbouring pixels must not crowd
        # either. Squared integer distances keep the ties exact.
        i, j = np.triu_indices(n, 1)
        dy = np.abs(rows[i] - rows[j])
        dy = np.minimum(dy, n - dy)
        dx = np.abs(perms[:, i] - perms[:, j])
        dx = np.minimum(dx, n - dx)
        spread = (dx * dx + dy * dy).min(axis=1)
        perms = perms[spread == spread.max()]
        # Among equally spread patterns prefer the least x-y correlation; all
        # permutations have the same variance, so the covariance (doubled to
        # stay integer) ranks them like Pearson's r.
        cov = np.abs(((2 * perms - (n - 1)) * (2 * rows - (n - 1))).sum(axis=1))
        perms = perms[cov == cov.min()]
    perms.flags.writeable = False
    return perms


def n_rooks(n: int, *, seed: int = 0) -> np.ndarray:
    """N-rooks sub-pixel sample offsets.

    The pixel is divided into an ``n`` x ``n`` grid; sample ``k`` sits at the
    centre of row ``k``, column ``perm[k]``, so every row and every column holds
    exactly one sample and each axis on its own is stratified like an ``n``-point
    grid. For ``n >= 3`` the permutation is never the identity or the
    anti-diagonal, whose samples lie on a line and so correlate x with y.
    Of the remaining permutations, those whose closest two samples are farthest
    apart (on the torus, as the pattern repeats from pixel to pixel), and then
    least correlated, are kept; ``seed`` picks one of these ties.

    Parameters
    ----------
    n : int
        Samples per pixel, 1 to 8.
    seed : int, optional
        Chooses among equally good permutations; the result is deterministic.

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` float32 array of ``(x, y)`` offsets from the pixel centre, each
        in ``[-0.5, 0.5)``. For ``n = 1`` this is ``[[0, 0]]``. The mean of
        each column is exactly 0.

    Raises
    ------
    ValueError
        If ``n`` is outside 1..8.
    """
    n = int(n)
    if not 1 <= n <= 8:
        raise ValueError(f"n_rooks: n must be between 1 and 8, got {n}")
    candidates = _best_rook_permutations(n)
    perm = candidates[int(np.random.default_rng(seed).integers(len(candidates)))]
    centres = (np.arange(n) + 0.5) / n - 0.5
    return np.stack([centres[perm], centres], axis=1).astype(np.float32)


def radial_power_spectrum(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Radially averaged power spectrum of a 2-D image, DC removed.

    Blue noise shows near-zero power at low frequencies rising to a flat
    plateau; white noise is flat everywhere.

    Parameters
    ----------
    image : numpy.ndarray
        2-D array, treated as one period of a tiling image.

    Returns
    -------
    freqs : numpy.ndarray
        Radial frequency of each bin, in cycles per image (along the first axis'
        length): 1, 2, 3, ... Bins that no frequency falls into are omitted.
    power : numpy.ndarray
        Mean of ``|FFT|**2 / image.size`` over the frequencies whose radius rounds
        to the bin. With this scaling white noise of variance ``v`` averages ``v``
        in every bin.

    Raises
    ------
    ValueError
        If ``image`` is not 2-D.
    """
    img = np.asarray(image, dtype=np.float64)
    if img.ndim != 2:
        raise ValueError(f"radial_power_spectrum: expected a 2-D image, got shape {img.shape}")
    h, w = img.shape
    power2d = np.abs(np.fft.fft2(img - img.mean())) ** 2 / img.size
    # Frequencies in cycles per image, with the second axis rescaled to the
    # first's units so a non-square image still gets circular bins.
    fy = np.fft.fftfreq(h) * h
    fx = np.fft.fftfreq(w) * h
    radius = np.hypot(fy[:, None], fx[None, :])
    bins = np.rint(radius).astype(np.int64).ravel()
    sums = np.bincount(bins, weights=power2d.ravel())
    counts = np.bincount(bins)
    keep = np.nonzero(counts)[0]
    keep = keep[keep > 0]  # bin 0 is DC, which the mean removal zeroed
    return keep.astype(np.float64), sums[keep] / counts[keep]
