"""Numpy references for the atmosphere (glsl/atmosphere/), in float64.

Written from the equations of Hillaire (EGSR 2020) and Bruneton (2017), not
from the shaders: the optical depth of an exponential atmosphere in closed form
and by fine quadrature, the transmittance LUT's (altitude, cos zenith) per
texel, single scattering by nested quadrature (the sun's transmittance marched
for every sample) and Hillaire's multiple-scattering psi_ms at one point.
Positions are metres with the planet's centre at (0, -R, 0), as in
glsl/model/layer.glsl.
"""

from __future__ import annotations

import numpy as np

PER_MM = 1e-6


class Air:
    """The medium of a schema value dict, per metre."""

    def __init__(self, values):
        self.R = float(values["planet_radius"])
        self.top = float(values["atmosphere_height"])
        self.beta_r = np.array(values["rayleigh_scattering"], float) * PER_MM
        self.h_r = float(values["rayleigh_scale_height"])
        self.mie_s = float(values["mie_scattering"]) * PER_MM
        self.mie_a = float(values["mie_absorption"]) * PER_MM
        self.h_m = float(values["mie_scale_height"])
        self.g = float(values["mie_g"])
        self.ozone = np.array(values["ozone_absorption"], float) * PER_MM
        self.oz_c = float(values["ozone_center"])
        self.oz_w = float(values["ozone_width"])
        self.albedo = np.array(values["ground_albedo"], float)

    # -- the medium ---------------------------------------------------------------------------
    def altitude(self, p):
        p = np.asarray(p, float)
        return np.sqrt(p[..., 0] ** 2 + (p[..., 1] + self.R) ** 2 + p[..., 2] ** 2) - self.R

    def rayleigh(self, h):
        return np.exp(-np.asarray(h)[..., None] / self.h_r) * self.beta_r

    def mie(self, h):
        return (np.exp(-np.asarray(h) / self.h_m) * self.mie_s)[..., None] * np.ones(3)

    def extinction(self, h):
        h = np.asarray(h)
        tent = np.maximum(0.0, 1.0 - np.abs(h - self.oz_c) / self.oz_w)
        mie_t = np.exp(-h / self.h_m) * (self.mie_s + self.mie_a)
        return self.rayleigh(h) + mie_t[..., None] + tent[..., None] * self.ozone

    # -- closed forms -------------------------------------------------------------------------
    def _tent_antiderivative(self, x):
        c, w = self.oz_c, self.oz_w
        u = np.clip(x - (c - w), 0.0, 2.0 * w)
        return np.where(u < w, u * u / (2 * w), w - (2 * w - u) ** 2 / (2 * w))

    def vertical_optical_depth(self, h0):
        """Optical depth (rgb) straight up from altitude h0 to the top, in closed form."""
        def exp_part(H):
            return H * (np.exp(-h0 / H) - np.exp(-self.top / H))
        oz = self._tent_antiderivative(self.top) - self._tent_antiderivative(h0)
        return self.beta_r * exp_part(self.h_r) + (self.mie_s + self.mie_a) * exp_part(self.h_m) + self.ozone * oz

    # -- rays ---------------------------------------------------------------------------------
    def sphere(self, o, d, h):
        """Both ray parameters where o + t d meets altitude h (nan where it misses)."""
        c = np.array([0.0, -self.R, 0.0])
        oc = np.asarray(o, float) - c
        b = np.sum(oc * d, -1)
        disc = b * b - (np.sum(oc * oc, -1) - (self.R + h) ** 2)
        s = np.sqrt(np.where(disc >= 0, disc, np.nan))
        return -b - s, -b + s

    def ray_end(self, o, d):
        """Distance to the top of the atmosphere or to the ground, whichever comes first; and whether ground."""
        g0, _ = self.sphere(o, d, 0.0)
        _, t1 = self.sphere(o, d, self.top)
        ground = np.isfinite(g0) & (g0 > 0)
        return np.where(ground, g0, t1), ground

    def optical_depth(self, o, d, length, n=4000):
        """Optical depth (rgb) along o + t d for t in [0, length] by the midpoint rule; broadcasts over o."""
        o = np.asarray(o, float)
        t = (np.arange(n) + 0.5) / n
        pts = o[..., None, :] + np.asarray(length)[..., None, None] * t[:, None] * d
        return self.extinction(self.altitude(pts)).sum(-2) * (np.asarray(length) / n)[..., None]

    def transmittance_to_sun(self, p, sun, n=400):
        end, ground = self.ray_end(p, np.broadcast_to(sun, np.shape(p)))
        T = np.exp(-self.optical_depth(p, sun, np.where(ground, 0.0, end), n))
        return np.where(ground[..., None], 0.0, T)

    # -- phases -------------------------------------------------------------------------------
    @staticmethod
    def rayleigh_phase(mu):
        return 3.0 / (16.0 * np.pi) * (1.0 + mu * mu)

    def mie_phase(self, mu):
        g = self.g
        return 3.0 / (8.0 * np.pi) * (1 - g * g) * (1 + mu * mu) / ((2 + g * g) * (1 + g * g - 2 * g * mu) ** 1.5)

    # -- scattering ---------------------------------------------------------------------------
    def single_scattering(self, o, d, sun, length=None, n=3000, n_sun=300):
        """(radiance per unit E, transmittance) of single scattering along o + t d; to the top/ground by default.

        The march is uniform in t, except a ray longer than 50 km, whose first 50 km
        (where the air is densest) get half the samples.
        """
        o, d, sun = (np.asarray(x, float) for x in (o, d, sun))
        end, _ = self.ray_end(o, d)
        L = float(end if length is None else min(length, end))
        edges = np.linspace(0, L, n + 1) if L <= 50e3 else np.concatenate(
            [np.linspace(0, 50e3, n // 2 + 1), np.linspace(50e3, L, n - n // 2 + 1)[1:]])
        mid, dt = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
        pts = o + mid[:, None] * d
        h = self.altitude(pts)
        sigma_t = self.extinction(h)
        tau = np.cumsum(sigma_t * dt[:, None], 0) - 0.5 * sigma_t * dt[:, None]  # to each midpoint
        mu = float(np.dot(d, sun))
        source = self.rayleigh(h) * self.rayleigh_phase(mu) + self.mie(h) * self.mie_phase(mu)
        Tsun = self.transmittance_to_sun(pts, sun, n_sun)
        radiance = np.sum(np.exp(-tau) * source * Tsun * dt[:, None], 0)
        return radiance, np.exp(-np.sum(sigma_t * dt[:, None], 0))

    def multiple_scattering_psi(self, h, mu_s, sqrt_dirs=8, n=200, n_sun=200):
        """Hillaire's psi_ms (equations 5-9) at altitude h for a sun at cos zenith mu_s, per unit E."""
        o = np.array([0.0, max(h, 1.0), 0.0])
        sun = np.array([np.sqrt(max(0.0, 1 - mu_s * mu_s)), mu_s, 0.0])
        k = (np.arange(sqrt_dirs) + 0.5) / sqrt_dirs
        phi, cos_t = np.meshgrid(2 * np.pi * k, 1 - 2 * k, indexing="ij")
        sin_t = np.sqrt(1 - cos_t ** 2)
        dirs = np.stack([sin_t * np.cos(phi), cos_t, sin_t * np.sin(phi)], -1).reshape(-1, 3)
        iso = 1.0 / (4.0 * np.pi)
        L2, fms = np.zeros(3), np.zeros(3)
        for d in dirs:
            end, ground = self.ray_end(o, d)
            t = (np.arange(n) + 0.5) / n * end
            pts = o + t[:, None] * d
            hh = self.altitude(pts)
            sigma_t, sigma_s = self.extinction(hh), self.rayleigh(hh) + self.mie(hh)
            dt = end / n
            tau = np.cumsum(sigma_t, 0) * dt - 0.5 * sigma_t * dt
            T = np.exp(-tau)
            L2 += np.sum(T * sigma_s * iso * self.transmittance_to_sun(pts, sun, n_sun), 0) * dt
            fms += np.sum(T * sigma_s * iso, 0) * dt * 4 * np.pi
            if ground:
                pg = o + end * d
                n_g = (pg - np.array([0.0, -self.R, 0.0])) / (self.R + self.altitude(pg))
                cos_sun = float(np.dot(n_g, sun))
                if cos_sun > 0:
                    T_end = np.exp(-np.sum(sigma_t, 0) * dt)
                    T_sun_g = np.exp(-self.optical_depth(pg + n_g * 0.01, sun, self.ray_end(pg + n_g * 0.01, sun)[0], 2000))
                    L2 += T_end * T_sun_g * cos_sun * self.albedo / np.pi
        L2 /= len(dirs)
        fms /= len(dirs)
        return L2 / (1 - fms)


def transmittance_lut_params(air: Air, size):
    """(h, mu) of every texel centre of a (width, height) transmittance LUT: Bruneton's mapping, r^2 form."""
    w, hgt = size
    x_mu = (np.arange(w) + 0.5 - 0.5) / (w - 1)
    x_r = (np.arange(hgt) + 0.5 - 0.5) / (hgt - 1)
    Rg, Rt = air.R, air.R + air.top
    H = np.sqrt(Rt ** 2 - Rg ** 2)
    rho = H * x_r[:, None]
    r = np.sqrt(rho ** 2 + Rg ** 2)
    d_min, d_max = Rt - r, rho + H
    d = d_min + x_mu[None, :] * (d_max - d_min)
    with np.errstate(invalid="ignore", divide="ignore"):
        mu = np.where(d == 0, 1.0, (H ** 2 - rho ** 2 - d ** 2) / (2 * r * d))
    return np.broadcast_to(r - Rg, mu.shape), np.clip(mu, -1, 1)
