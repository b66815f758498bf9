"""Absorption raised by surface roughness: light reflected between the asperities is absorbed again.

The paper puts its under-predicted depths at low fluence (Fig. 10, Colina et al.'s target of 0.7 um
roughness) down to this (Zhong et al. 2024, Sec. 4). The model here is the geometric-optics
V-groove picture of rough metal absorptance (Bergström, Powell & Kaplan, J. Appl. Phys. 101 (2007)
113504, and J. Appl. Phys. 103 (2008) 103515, which ray-trace measured and synthetic surfaces):

- the profile is a symmetric triangular wave of arithmetic mean roughness Ra and mean spacing RSm
  (ISO 4287), so its facets are inclined by theta with tan(theta) = 8 Ra / RSm (a triangle of
  peak-to-valley height Rt has Ra = Rt / 4 and rises Rt over RSm / 2);
- light at normal incidence leaves a facet at 2 theta from the normal of the mean surface; it hits
  the facing facet when theta > 30 degrees, the rays arriving on a facet's lower part
  f_2 = 4 sin^2(theta) - 1 of it (derived for this profile: a ray at distance x from the groove
  bottom meets the other facet below the rim when x < (4 sin^2 theta - 1) L, L the facet's
  horizontal extent), and every ray by theta = 45 degrees; beyond 45 degrees a third reflection
  appears, which this model refuses;
- each reflection takes the normal-incidence reflectivity R of the heated surface, so the effective
  reflectivity is R_eff = (1 - f_2) R + f_2 R^2 (the facets' oblique incidence, 30-45 degrees,
  changes a metal's R by under 1 % for the average of the two polarisations, and is neglected).

Capillary forces smooth a melt's ripples of wavelength RSm in about 1 / (2 nu k^2), k = 2 pi / RSm
(nu = 5.5e-7 m2/s for liquid Al): 0.6 us for RSm = 5 um, so the roughness stays through a
nanosecond pulse and is not faded.
"""

import math

from numba import njit

#: the largest facet slope [degrees] of the model (two reflections at most)
MAX_FACET_SLOPE_DEG = 45.0
#: below this slope [degrees] no ray meets a second facet
SINGLE_REFLECTION_SLOPE_DEG = 30.0


def facet_slope_deg(roughness_um, spacing_um):
    """Facet inclination theta [degrees] of the triangular profile: tan(theta) = 8 Ra / RSm."""
    return math.degrees(math.atan2(8.0 * roughness_um, spacing_um))


def double_reflection_fraction(slope_deg):
    """Fraction [1] of normally incident rays reflected twice by a V-groove of facet slope theta [degrees]:
    0 up to 30 degrees, 4 sin^2(theta) - 1 up to 45 (the model's limit)."""
    if not 0.0 <= slope_deg <= MAX_FACET_SLOPE_DEG + 1e-9:
        raise ValueError(f"facet slope {slope_deg:g} degrees: the V-groove model holds for 0-45 degrees")
    if slope_deg <= SINGLE_REFLECTION_SLOPE_DEG:
        return 0.0
    return min(1.0, 4.0 * math.sin(math.radians(slope_deg)) ** 2 - 1.0)


def profile_spacing_um(roughness_um, spacing_um):
    """RSm [um] of the profile: ``spacing_um``, or for None 8 Ra (45-degree facets, the model's upper bound)."""
    return 8.0 * roughness_um if spacing_um is None else spacing_um


def profile_double_reflection_fraction(roughness_um, spacing_um):
    """f_2 [1] of a profile of roughness Ra [um] and spacing RSm [um] (None: :func:`profile_spacing_um`); 0 for
    Ra = 0."""
    if roughness_um == 0:
        return 0.0
    return double_reflection_fraction(facet_slope_deg(roughness_um, profile_spacing_um(roughness_um, spacing_um)))


@njit(cache=True)
def rough_reflectivity(R, double_fraction):
    """Effective reflectivity [1] of the rough surface, (1 - f_2) R + f_2 R^2, from the smooth surface's R."""
    return R * (1.0 - double_fraction * (1.0 - R))
