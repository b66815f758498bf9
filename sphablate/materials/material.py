"""The :class:`Material`: numpy-facing property methods over the shared numba kernels."""

from collections import namedtuple

import numpy as np
from numba import njit

from ..physics import losses, optics, removal, thermo
from ..physics.constants import ELEMENTARY_CHARGE
from ..physics.optics import ABOVE_ONSET_MODELS, MAX_WAVELENGTH_M, MIN_WAVELENGTH_M
from .schema import MaterialError, check_document

#: Everything a kernel needs, in SI units: scalars and numpy arrays only, so numba can take it.
KernelParams = namedtuple(
    "KernelParams",
    [
        "atomic_mass", "valence", "melting_point", "critical_temperature", "latent_heat_vaporisation",
        "phase_explosion_fraction", "dielectric_fraction", "dielectric_conductivity", "dielectric_switch",
        "vapour_A0", "vapour_B0", "vaporisation_coefficient",
        "convection_coefficient", "emissivity", "ambient_temperature", "lorenz_number",
        "constant_properties", "density_300", "heat_capacity_300", "conductivity_300", "above_onset_model",
        "solid_density_T", "solid_density", "liquid_density_T", "liquid_density",
        "solid_cp_T", "solid_cp", "liquid_cp_T", "liquid_cp",
        "solid_conductivity_T", "solid_conductivity",
        "solid_resistivity_T", "solid_resistivity", "liquid_resistivity_T", "liquid_resistivity",
        "seg_T", "seg_c", "seg_s", "seg_h",
        "ld_plasma_energy", "ld_f", "ld_gamma", "ld_omega",
        "ionisation_energy", "partition_ratio", "electron_neutral_cross_section", "knudsen_temperature_ratio",
        "plume_mach_number",
    ],
)


#: the scalar kernels the Material evaluates over arrays, by position in _evaluate's branches
_REAL_KERNELS = ("density", "heat_capacity", "effective_heat_capacity", "conductivity", "enthalpy", "temperature",
                 "electrical_resistivity", "vapour_pressure", "evaporation_flux", "ejection_velocity", "heat_loss_flux")


@njit(cache=True)
def _evaluate(which, x, p):
    """One real-valued kernel (selected by its index in _REAL_KERNELS) over a 1-D array.

    A single compiled function with a branch per kernel: numba caches it once,
    whereas kernels passed as first-class arguments are recompiled in every process.
    """
    out = np.empty(x.size)
    for i in range(x.size):
        v = x[i]
        if which == 0:
            out[i] = thermo.density(v, p)
        elif which == 1:
            out[i] = thermo.heat_capacity(v, p)
        elif which == 2:
            out[i] = thermo.effective_heat_capacity(v, p)
        elif which == 3:
            out[i] = thermo.conductivity(v, p)
        elif which == 4:
            out[i] = thermo.enthalpy(v, p)
        elif which == 5:
            out[i] = thermo.temperature(v, p)
        elif which == 6:
            out[i] = thermo.electrical_resistivity(v, p)
        elif which == 7:
            out[i] = removal.vapour_pressure(v, p)
        elif which == 8:
            out[i] = removal.evaporation_flux(v, p)
        elif which == 9:
            out[i] = removal.ejection_velocity(v, p)
        else:
            out[i] = losses.heat_loss_flux(v, p)
    return out


@njit(cache=True)
def _refractive_indices(T, wavelength, p):
    out = np.empty(T.size, dtype=np.complex128)
    for i in range(T.size):
        out[i] = optics.refractive_index(T[i], wavelength[i], p)
    return out


def _apply(name, x, p):
    x = np.asarray(x, dtype=float)
    return _evaluate(_REAL_KERNELS.index(name), np.ascontiguousarray(x).ravel(), p).reshape(x.shape)[()]


class Material:
    """A material's properties as vectorised functions of temperature, in SI units.

    Valid from 300 K to the critical temperature. Build it with
    :func:`sphablate.materials.load`. ``T`` arguments accept scalars or arrays;
    wavelengths are in metres and must lie in 200-2000 nm.

    Attributes: ``name``, ``melting_point``, ``boiling_point``,
    ``critical_temperature`` [K], ``atomic_mass`` [kg], ``latent_heat_fusion``,
    ``latent_heat_vaporisation`` [J/kg], ``parameters`` (the resolved named
    parameters) and ``document`` (the material file, ``extends`` resolved).
    """

    def __init__(self, name, parameters, tables, solid_optics, document, dielectric_transition=True,
                 constant_properties=False):
        self.name = name
        self.parameters = dict(parameters)
        self.document = document
        self._tables = tables
        self._solid_optics = solid_optics
        self.dielectric_transition = dielectric_transition
        self.constant_properties = constant_properties
        par = self.parameters
        self.melting_point = par["melting_point_K"]
        self.boiling_point = par["boiling_point_K"]
        self.critical_temperature = par["critical_temperature_K"]
        self.atomic_mass = par["atomic_mass_kg"]
        self.latent_heat_fusion = par["latent_heat_fusion_J_kg"]
        self.latent_heat_vaporisation = par["latent_heat_vaporisation_J_kg"]
        self.params = self._kernel_params()

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_document(cls, doc, overrides):
        """Validate a parsed material document (and parameter overrides) into a Material
        (:func:`~sphablate.materials.schema.check_document`)."""
        return cls(*check_document(doc, overrides), doc)

    def with_options(self, dielectric_transition=None, constant_properties=None):
        """A copy with the paper's k = 2000 W/(m K) switch and/or room-temperature properties set.

        ``constant_properties=True`` freezes density, heat capacity and
        conductivity at their 300 K values in both phases (latent heats kept).
        """
        return Material(
            self.name, self.parameters, self._tables, self._solid_optics, self.document,
            self.dielectric_transition if dielectric_transition is None else dielectric_transition,
            self.constant_properties if constant_properties is None else constant_properties,
        )

    def _liquid_resistivity_nodes(self):
        """Piecewise-linear liquid rho_e(T): measured line, then the near-critical node, then continued."""
        par = self.parameters
        Tm, rho_m = par["melting_point_K"], par["liquid_resistivity_at_melting_Ohm_m"]
        slope = par["liquid_resistivity_slope_Ohm_m_K"]
        onset = par["dielectric_fraction"] * par["critical_temperature_K"]
        T_lin = par["liquid_resistivity_linear_to_K"]
        far = 2.0 * par["critical_temperature_K"]
        near = par["liquid_resistivity_near_critical_Ohm_m"]
        if near is None:
            return np.array([Tm, far]), np.array([rho_m, rho_m + slope * (far - Tm)])
        rho_lin = rho_m + slope * (T_lin - Tm)
        late_slope = (near - rho_lin) / (onset - T_lin)
        T = np.array([Tm, T_lin, onset, far])
        return T, np.array([rho_m, rho_lin, near, near + late_slope * (far - onset)])

    def _kernel_params(self):
        par, tab = self.parameters, {k: tuple(np.array(x) for x in v) for k, v in self._tables.items()}
        at_300 = {key: float(np.interp(300.0, *tab[f"solid_{key}"])) for key in
                  ("density_kg_m3", "heat_capacity_J_kgK", "conductivity_W_mK")}
        if self.constant_properties:
            cp = (np.array([300.0]), np.array([at_300["heat_capacity_J_kgK"]]))
            tab["solid_heat_capacity_J_kgK"] = tab["liquid_heat_capacity_J_kgK"] = cp
        seg = thermo.enthalpy_segments(*tab["solid_heat_capacity_J_kgK"], *tab["liquid_heat_capacity_J_kgK"],
                                       par["melting_point_K"], par["latent_heat_fusion_J_kg"], par["melting_range_K"])
        which = par["vapour_pressure_constants"]
        res_T, res = self._liquid_resistivity_nodes()
        so = self._solid_optics
        return KernelParams(
            atomic_mass=par["atomic_mass_kg"],
            valence=par["valence"],
            melting_point=par["melting_point_K"],
            critical_temperature=par["critical_temperature_K"],
            latent_heat_vaporisation=par["latent_heat_vaporisation_J_kg"],
            phase_explosion_fraction=par["phase_explosion_fraction"],
            dielectric_fraction=par["dielectric_fraction"],
            dielectric_conductivity=par["dielectric_conductivity_W_mK"],
            dielectric_switch=self.dielectric_transition,
            vapour_A0=par[f"vapour_pressure_A0_{which}"],
            vapour_B0=par[f"vapour_pressure_B0_{which}_K"],
            vaporisation_coefficient=par["vaporisation_coefficient"],
            convection_coefficient=par["convection_coefficient_W_m2K"],
            emissivity=par["emissivity"],
            ambient_temperature=par["ambient_temperature_K"],
            lorenz_number=par["lorenz_number_W_Ohm_K2"],
            constant_properties=self.constant_properties,
            density_300=at_300["density_kg_m3"],
            heat_capacity_300=at_300["heat_capacity_J_kgK"],
            conductivity_300=at_300["conductivity_W_mK"],
            above_onset_model=ABOVE_ONSET_MODELS[par["optics_above_onset"]],
            solid_density_T=tab["solid_density_kg_m3"][0],
            solid_density=tab["solid_density_kg_m3"][1],
            liquid_density_T=tab["liquid_density_kg_m3"][0],
            liquid_density=tab["liquid_density_kg_m3"][1],
            solid_cp_T=tab["solid_heat_capacity_J_kgK"][0],
            solid_cp=tab["solid_heat_capacity_J_kgK"][1],
            liquid_cp_T=tab["liquid_heat_capacity_J_kgK"][0],
            liquid_cp=tab["liquid_heat_capacity_J_kgK"][1],
            solid_conductivity_T=tab["solid_conductivity_W_mK"][0],
            solid_conductivity=tab["solid_conductivity_W_mK"][1],
            solid_resistivity_T=tab["solid_resistivity_Ohm_m"][0],
            solid_resistivity=tab["solid_resistivity_Ohm_m"][1],
            liquid_resistivity_T=res_T,
            liquid_resistivity=res,
            seg_T=seg[0],
            seg_c=seg[1],
            seg_s=seg[2],
            seg_h=seg[3],
            ld_plasma_energy=so["plasma_energy_eV"],
            ld_f=np.array(so["oscillator_strengths"]),
            ld_gamma=np.array(so["damping_eV"]),
            ld_omega=np.array(so["resonance_eV"]),
            ionisation_energy=par["ionisation_energy_eV"] * ELEMENTARY_CHARGE,
            partition_ratio=par["ion_to_neutral_partition_ratio"],
            electron_neutral_cross_section=par["electron_neutral_absorption_cross_section_m5"],
            knudsen_temperature_ratio=par["knudsen_layer_temperature_ratio"],
            plume_mach_number=par["plume_expansion_mach_number"],
        )

    # ------------------------------------------------------------------ thermophysics
    def density(self, T):
        """Mass density rho(T) [kg/m3]."""
        return _apply("density", T, self.params)

    def heat_capacity(self, T):
        """Sensible specific heat capacity c_p(T) [J/(kg K)]."""
        return _apply("heat_capacity", T, self.params)

    def effective_heat_capacity(self, T):
        """dh/dT [J/(kg K)]: c_p plus L_f / w inside the melting range."""
        return _apply("effective_heat_capacity", T, self.params)

    def conductivity(self, T):
        """Thermal conductivity k(T) [W/(m K)], with the 2000 W/(m K) switch above 0.8 T_c if on."""
        return _apply("conductivity", T, self.params)

    def enthalpy(self, T):
        """Specific enthalpy h(T) [J/kg] relative to 300 K, latent heat of fusion included."""
        return _apply("enthalpy", T, self.params)

    def temperature(self, h):
        """Temperature T(h) [K], the inverse of :meth:`enthalpy`."""
        return _apply("temperature", h, self.params)

    def electrical_conductivity(self, T):
        """Electrical conductivity sigma(T) = 1 / rho_e(T) [S/m]."""
        return 1.0 / _apply("electrical_resistivity", T, self.params)

    # ------------------------------------------------------------------ optics
    def _wavelengths(self, T, wavelength):
        wl = np.asarray(wavelength, dtype=float)
        bad = wl[(wl < MIN_WAVELENGTH_M * (1 - 1e-12)) | (wl > MAX_WAVELENGTH_M * (1 + 1e-12))]
        if bad.size:
            raise MaterialError(
                f"wavelength = {bad.flat[0] * 1e9:g} nm: the optical model covers 200-2000 nm only"
            )
        T, wl = np.broadcast_arrays(np.asarray(T, dtype=float), wl)
        return T, wl

    def _index(self, T, wavelength):
        T, wl = self._wavelengths(T, wavelength)
        n = _refractive_indices(np.ascontiguousarray(T).ravel(),
                                np.ascontiguousarray(wl).ravel(), self.params)
        return n.reshape(T.shape), wl

    def refractive_index(self, T, wavelength):
        """(n_R, n_I) at T [K] and wavelength [m]: Lorentz-Drude solid, Drude/Fresnel liquid (Eq. 18)."""
        n, _ = self._index(T, wavelength)
        return n.real[()], n.imag[()]

    def solid_reflectivity(self, wavelength):
        """Constant reflectivity of the solid at a wavelength [m]: the override if set, else Lorentz-Drude."""
        if self.parameters["solid_reflectivity_override"] is not None:
            self._wavelengths(300.0, wavelength)
            return np.full(np.shape(wavelength), self.parameters["solid_reflectivity_override"])[()]
        return self.reflectivity(300.0, wavelength)

    def reflectivity(self, T, wavelength, solid_reflectivity=None):
        """Normal-incidence reflectivity R(T, lambda) (Eq. 17).

        Below T_m the solid's constant value: ``solid_reflectivity`` if given,
        else the material's (override or Lorentz-Drude).
        """
        n, wl = self._index(T, wavelength)
        R = ((n.real - 1) ** 2 + n.imag**2) / ((n.real + 1) ** 2 + n.imag**2)
        T_b = np.broadcast_to(np.asarray(T, dtype=float), R.shape)
        if solid_reflectivity is None and self.parameters["solid_reflectivity_override"] is not None:
            solid_reflectivity = self.parameters["solid_reflectivity_override"]
        if solid_reflectivity is not None:
            R = np.where(T_b < self.melting_point, solid_reflectivity, R)
        return R[()]

    def absorption_coefficient(self, T, wavelength):
        """Optical absorption coefficient alpha = 4 pi n_I / lambda [1/m] (Eq. 20)."""
        n, wl = self._index(T, wavelength)
        return (4.0 * np.pi * n.imag / wl)[()]

    # ------------------------------------------------------------------ removal and losses
    def vapour_pressure(self, T):
        """Saturated vapour pressure P_v(T) [Pa] (Eq. 16) with the selected constants."""
        return _apply("vapour_pressure", T, self.params)

    def evaporation_flux(self, T):
        """Hertz-Knudsen mass flux [kg/(m2 s)] (Eq. 15, beta = 0.82)."""
        return _apply("evaporation_flux", T, self.params)

    def ejection_velocity(self, T):
        """Phase-explosion ejection velocity [m/s] (Eq. 14)."""
        return _apply("ejection_velocity", T, self.params)

    def heat_loss_flux(self, T):
        """Convective plus radiative loss [W/m2] (Eq. 9)."""
        return _apply("heat_loss_flux", T, self.params)

    @property
    def phase_explosion_temperature(self):
        """T at which a surface particle is ejected: 0.91 T_c [K]."""
        return self.parameters["phase_explosion_fraction"] * self.critical_temperature

    @property
    def dielectric_onset_temperature(self):
        """T above which the liquid turns semi-transparent: 0.8 T_c [K]."""
        return self.parameters["dielectric_fraction"] * self.critical_temperature

    def __repr__(self):
        return f"Material({self.name!r}, T_c={self.critical_temperature:g} K)"
