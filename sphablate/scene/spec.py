"""What a scene may contain: every key with its default, a one-line doc and its value type.

Validation, defaults, the commented YAML of ``sphablate scene --defaults`` and the JSON Schema of
``sphablate scene --json-schema`` are all generated from :data:`SPEC`.
"""

from __future__ import annotations

from typing import Any

from sphablate.physics.pulse_duration import PULSE_DURATION_DEFINITIONS
from sphablate.schema import Bool, Choice, Mapping, Number, NumberList, NumberOrAuto, Param, Text

__all__ = ["AUTO_ERROR_COEFFICIENT", "AUTO_SPACINGS_UM", "PREDICTION_SPACINGS_UM", "REFERENCE_SPACING_UM", "SECTIONS",
           "SPEC", "VALIDATED_RANGES"]

#: spacings [um] of the prediction's refinement, coarsest first (each halves the last; 0.4 um sinks divide by each)
PREDICTION_SPACINGS_UM = (0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625)

SPEC: dict[str, Any] = {
    "material": Param("aluminium", "built-in material name or path to a material file", Text()),
    "material_parameters": Param(
        {}, "overrides of the material's named parameters, e.g. {critical_temperature_K: 7500}",
        Mapping()),
    "laser": {
        "wavelength_nm": Param(515, "laser wavelength", Number(200, 2000, unit="nm")),
        "pulse_duration_ns": Param(10, "pulse duration, as pulse_duration_definition says (at most 1 ms: beyond, "
                                   "nothing is nanosecond ablation)", Number(0, 1e6, low_open=True, unit="ns")),
        "pulse_duration_definition": Param(
            "window", "what pulse_duration_ns is: window (the Eq. 12 window tau itself, peak at tau/2: the paper's "
            "reading, I_max = 2.154 F / tau, its check values) or fwhm (the full width at half maximum of the "
            "Eq. 12 profile, a laser's pulse duration by convention; the window is then 2.235x longer: what a "
            "dataset card's prediction runs)", Choice(*PULSE_DURATION_DEFINITIONS)),
        "fluence_J_cm2": Param(7.5, "pulse fluence over the irradiated area (at most 10 kJ/cm2, 200x the paper's "
                               "largest: beyond, the depth bound overflows)", Number(0, 1e4, unit="J/cm2")),
        "temporal_profile": Param(
            "zhong2024", "Eq. 12 of Zhong et al. 2024 on its window 0 <= t <= tau, peak at tau/2, "
            "normalised to the fluence", Choice("zhong2024")),
        "spatial_profile": Param(
            "flat", "fluence over the surface: flat (the whole irradiated area: the paper), gaussian "
            "(F0 exp(-2 r^2 / w^2), w = spot_radius_um) or top_hat (F0 within r <= spot_radius_um), centred "
            "on the box", Choice("flat", "gaussian", "top_hat")),
        "spot_radius_um": Param(None, "the 1/e^2 radius w (gaussian) or the radius (top_hat); null for flat",
                                Number(0, low_open=True, unit="um", nullable=True)),
        "fluence_convention": Param(
            "peak", "what fluence_J_cm2 is: peak (F0 on the axis) or average (E / (pi w^2) = F0 / 2 for "
            "gaussian; the same as peak for flat and top_hat)", Choice("peak", "average")),
        "pulse_energy_uJ": Param(
            None, "pulse energy E instead of fluence_J_cm2: F0 = 2 E / (pi w^2) (gaussian), E / (pi R^2) "
            "(top_hat); null: fluence_J_cm2 holds", Number(0, low_open=True, unit="uJ", nullable=True)),
        "pulses": Param(1, "number of pulses N of a pulse train", Number(1, integer=True)),
        "repetition_rate_kHz": Param(
            None, "pulse repetition rate f of a train (pulse k starts at k / f); null for one pulse",
            Number(0, low_open=True, unit="kHz", nullable=True)),
        "solid_reflectivity": Param(
            None, "solid reflectivity R; null: the material's value for this wavelength",
            Number(0, 1, high_open=True, nullable=True)),
    },
    "domain": {
        "dimension": Param(3, "1 (column), 2 (x-z slab), 3, or auto (3D box; the solver may use a 1D "
                                 "column where the sides cannot reach the axis)", Choice(1, 2, 3, "auto")),
        "size_um": Param(
            [4.8, 4.8, 10.4], "whole box incl. boundary layers: 1D [depth], 2D [x, depth], "
            "3D [x, y, depth]", NumberList(Number(0, low_open=True, unit="um"), min_length=1)),
        "spacing_um": Param(0.2, "particle spacing dx; each size must be a multiple of it; auto: the coarsest "
                                 "of 0.4, 0.2, 0.1, 0.05, 0.025 um that numerics.depth_tolerance allows",
                            NumberOrAuto(0, low_open=True, unit="um")),
        "boundary_layers": Param(2, "thermal sink particle layers at 300 K on the sides and bottom (with "
                                    "spacing auto: layers of 0.2 um, the sinks keep that thickness)",
                                 Number(0, integer=True)),
        "smoothing_length_ratio": Param(1.5, "smoothing length h / dx",
                                        Number(1.0, 2.5, low_open=True)),
    },
    "physics": {
        "evaporation": Param(True, "surface evaporation", Bool()),
        "phase_explosion": Param(True, "phase explosion removal", Bool()),
        "temperature_dependent_properties": Param(
            True, "temperature-dependent properties; false: the 300 K values throughout", Bool()),
        "fresnel_reflectivity": Param(
            True, "Fresnel reflectivity of the heated surface; false: solid reflectivity throughout",
            Bool()),
        "dielectric_transition": Param(True, "dielectric transition: k = 2000 W/(m K) above 0.8 Tc",
                                       Bool()),
        "dielectric_transition_pairs": Param(
            "interval", "how k = 2000 W/(m K) above 0.8 Tc enters a pair: particle (each particle's k, the "
            "harmonic mean of Eq. 8: the paper) or interval (the part of the pair's temperature interval "
            "above 0.8 Tc takes 2000, the rest the metal's mean: the same continuum, converges with dx)",
            Choice("particle", "interval")),
        "heat_loss": Param(True, "heat loss at the free surface", Bool()),
        "density_in_conduction": Param("temperature", "density used in heat conduction",
                                       Choice("temperature", "lattice")),
        "plume_shielding": Param(
            False, "shielding by the removed material above the surface: the evaporated vapour (inverse "
            "bremsstrahlung, Saha ionisation) and the phase-explosion droplets (Rayleigh, or Mie spheres of the "
            "material's droplet_radius_nm) attenuate the beam (Beer-Lambert); false: the paper's model, the "
            "light reaches the surface", Bool()),
        "surface_roughness_um": Param(
            0.0, "arithmetic mean roughness Ra of the target; > 0 raises the absorption by reflections between "
                 "the asperities (V-groove model); 0: smooth, the paper's model", Number(0, unit="um")),
        "roughness_spacing_um": Param(
            None, "mean spacing RSm of the roughness profile (facet slope tan = 8 Ra / RSm, at most 45 degrees); "
                  "null: 8 Ra, 45-degree facets, the model's upper bound on the absorption",
            Number(0, low_open=True, unit="um", nullable=True)),
    },
    "numerics": {
        "max_time_step_s": Param(5.0e-12, "upper bound of the time step",
                                 Number(0, low_open=True, unit="s")),
        "max_time_step_between_pulses_s": Param(
            None, "upper bound of the time step while no pulse is on (between the pulses of a train, after the "
            "last); null: none, the other step limits (temperature change, mass loss, the diffusion limit of the "
            "explicit update) set it", Number(0, low_open=True, unit="s", nullable=True)),
        "dark_time_stepping": Param(
            "implicit", "the time between the pulses of a train once the surface has solidified: implicit (backward-"
            "Euler steps of the same conduction, growing through the gap, exact to the energy audit: two pulses at "
            "10 kHz take 2.5x the steps of one, not 1e4x; 1D columns with the open surface and no plume "
            "shielding, elsewhere explicit) or explicit (every step explicit, at most "
            "max_time_step_between_pulses_s)", Choice("implicit", "explicit")),
        "max_temperature_change_K": Param(30, "largest temperature change per step",
                                          Number(0, low_open=True, unit="K")),
        "max_mass_loss_fraction": Param(1.0e-3, "largest mass fraction a particle loses per step",
                                        Number(0, 1, low_open=True)),
        "depth_tolerance": Param(0.02, "relative discretisation error of the depth that domain.spacing_um: auto "
                                       "aims at", Number(0, 1, low_open=True)),
        "finest_spacing_um": Param(
            PREDICTION_SPACINGS_UM[-1], "the finest spacing of the prediction's refinement (sphablate predict, "
            "the study's predictions, sphablate onset): it stops there, converged or not, and says which; coarser "
            "is cheaper and less sure", Choice(*PREDICTION_SPACINGS_UM)),
        "end_time_ns": Param(None, "simulated end time; null: the pulse duration",
                             Number(0, low_open=True, unit="ns", nullable=True)),
        "surface_detection": Param("voxel", "free-surface particle detection",
                                   Choice("voxel", "divergence")),
        "laser_absorption": Param(
            "one_spacing", "where the absorbed laser energy goes: one_spacing (all in one spacing of material, "
            "shared by surface_detection: the paper) or beer_lambert (Eq. 10 integrated over each particle's "
            "depth with its alpha(T), Eq. 20)", Choice("one_spacing", "beer_lambert")),
        "surface_temperature": Param(
            "particle", "the temperature of the surface that sets R, evaporation and the heat loss: particle (the "
            "surface particle's, its mean over a spacing: the paper) or extrapolated (linearly from the centres "
            "of the surface particle and the one below to its top face, at most T_c)",
            Choice("particle", "extrapolated")),
        "phase_explosion_front": Param(
            "held_conduction", "the surface temperature once phase explosion has begun in a column: "
            "held_conduction (0.91 T_c, the removal front's temperature, while the surface particle and the next "
            "one still gain heat, the conduction into the target included: the continuum's front, its end too; "
            "then the particle's again until the next ejection), held (0.91 T_c while the net flux at 0.91 T_c is "
            "positive, conduction left out: ends late, 6-9 % deep at 10 ns just above the onset), or particle "
            "(the surface particle's, so each ejection exposes the mean of a colder particle that reflects like "
            "the solid: the paper's literal rule; identical to both where nothing is ejected)",
            Choice("particle", "held", "held_conduction")),
        "free_surface": Param(
            "open", "the kernel support at the free surface: open (truncated: the paper) or mirror (each missing "
            "neighbour above the surface is the mirror image of a particle below, as an extra pair that "
            "conserves energy)", Choice("open", "mirror")),
        "reduce": Param(True, "simulate the smallest equivalent model (mirror symmetry, untouched depth, "
                              "1D for dimension auto, a gaussian or top_hat crater as 1D columns where "
                              "lateral heat flow cannot matter); false: the box as given", Bool()),
        "crater_model": Param(
            "auto", "how a gaussian or top_hat crater is simulated (dimension 3 or auto): auto (independent 1D "
            "columns where the lateral diffusion length is short against the beam's gradient length, else 3D; "
            "with reduce: true), columns, or 3d", Choice("auto", "columns", "3d")),
        "crater_columns": Param(16, "1D columns (radii from the axis to 1.5 w) of a gaussian crater simulated as "
                                    "independent columns", Number(2, integer=True)),
    },
    "output": {
        "probe_depths_um": Param([0.0, 0.2, 0.4, 0.6, 0.8],
                                 "depths below the initial surface with temperature histories; "
                                 "< box depth", NumberList(Number(0, unit="um"))),
        "snapshot_times_ns": Param([], "times of full particle snapshots; <= end time",
                                   NumberList(Number(0, unit="ns"))),
        "history_interval_ns": Param(None, "interval of recorded histories; null: end time / 500",
                                     Number(0, low_open=True, unit="ns", nullable=True)),
        "crater_depth_threshold_um": Param(0.01, "depth that defines the crater diameter (gaussian, top_hat)",
                                           Number(0, low_open=True, unit="um")),
    },
}


#: laser parameters over which Zhong et al. (2024) validated the model (their Sec. 4); a scene
#: outside them runs, with a warning (:meth:`Scene.scope_warnings`)
VALIDATED_RANGES = {
    "laser.wavelength_nm": (515.0, 1064.0, "nm"),
    "laser.pulse_duration_ns": (0.5, 35.0, "ns"),
    "laser.fluence_J_cm2": (0.5, 46.5, "J/cm2"),
}


#: spacings [um] that ``domain.spacing_um: auto`` chooses from, coarsest first (each halves the last)
AUTO_SPACINGS_UM = (0.4, 0.2, 0.1, 0.05, 0.025)
#: the spacing [um] whose layers ``domain.boundary_layers`` counts with ``spacing_um: auto``
REFERENCE_SPACING_UM = 0.2
#: the error model behind ``spacing_um: auto``: relative depth error = A dx / L with L = sqrt(a tau) the
#: thermal diffusion length of the pulse (a: the material's 300 K diffusivity). A is the largest of the
#: default model's measured errors at 0.2 um against its converged depth (1D columns, dielectric
#: transition on; docs/solver.md, Convergence): 0.145 (515 nm, 10 ns, 25 J/cm2), 0.17 (532 nm, 10 ns,
#: 15 J/cm2), 0.06 (1064 nm, 35 ns, 46.5 J/cm2)
AUTO_ERROR_COEFFICIENT = 0.17

#: the scene's sections (the keys of :data:`SPEC` that are mappings)
SECTIONS = tuple(key for key, item in SPEC.items() if isinstance(item, dict))
