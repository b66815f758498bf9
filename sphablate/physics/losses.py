"""Surface heat loss by convection and radiation, Eq. 9 (Zhong et al. 2024, after their ref. [16]).

    q_loss = h_c (T_s - T_0) + eps sigma_B (T_s^4 - T_0^4)      [W/m2]

with h_c = 20 W/(m2 K), eps = 0.09 and T_0 = 300 K from the material file.
"""

from numba import njit

from .constants import STEFAN_BOLTZMANN


@njit(cache=True)
def heat_loss_flux(T, p):
    """Heat-loss flux q_loss(T) [W/m2] from a surface at temperature T [K]."""
    T0 = p.ambient_temperature
    return p.convection_coefficient * (T - T0) + p.emissivity * STEFAN_BOLTZMANN * (T**4 - T0**4)
