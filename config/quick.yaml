# The quick study: the same DAG as config/config.yaml on coarse, cheap scenes (CI).
#   snakemake --cores 2 --configfile config/quick.yaml
# This file is merged over config/config.yaml, so every key that differs is restated here.

study: quick
datasets_dir: data/experimental
numba_cache_dir: .numba_cache
scene:
  material: aluminium
  numerics:
    max_time_step_s: 5.0e-11

fluence_points: 3
include_measured_fluences: true

variants:
  full: {}
  no_evaporation:
    physics:
      evaporation: false
  # -- ablation study (snakemake ablation_study; docs/ablation.md): one piece of physics off --
  no_phase_explosion:        # evaporation the only removal
    physics: {phase_explosion: false}
  constant_properties:       # 300 K properties throughout, as the earlier SPH model of Alshaer et al.
    physics: {temperature_dependent_properties: false}
  constant_reflectivity:     # the solid's reflectivity throughout (no R(T) of the heated surface)
    physics: {fresnel_reflectivity: false}
  no_dielectric_transition:  # no k = 2000 W/(m K) above 0.8 Tc (Wiedemann-Franz continues)
    physics: {dielectric_transition: false}
  no_heat_loss:              # no convection/radiation at the free surface (Eq. 9)
    physics: {heat_loss: false}
  divergence_surface:        # Eq. 13 surface detection instead of the voxel grid
    numerics: {surface_detection: divergence}
  lattice_density:           # the fixed lattice's density m/dx^3 in the SPH sums instead of rho(T)
    physics: {density_in_conduction: lattice}
  # -- what the paper leaves out and names as the cause of its disagreements (Sec. 4): one piece on --
  plume_shielding:           # the evaporated vapour and ejected droplets attenuate the beam (Beer-Lambert)
    physics: {plume_shielding: true}
  rough_surface:             # Colina et al.'s 0.7 um roughness (every dataset), V-groove absorption
    physics: {surface_roughness_um: 0.7}
  plume_fast_expansion:      # shielding with the plume growing at 3 c_s (a free plume's front) instead of c_s
    physics: {plume_shielding: true}
    material_parameters: {plume_expansion_mach_number: 3.0}
  rough_surface_40deg:       # 0.7 um with RSm = 6.67 um: 40-degree facets, 65 % of rays reflected twice
    physics: {surface_roughness_um: 0.7, roughness_spacing_um: 6.67}
  # -- uncertain inputs (docs/physics_notes.md Sec. 5); a value equal to the material's own shares full's runs --
  Tc_6000: {material_parameters: {critical_temperature_K: 6000}}
  Tc_6700: {material_parameters: {critical_temperature_K: 6700}}   # Morel 2009 (the default material)
  Tc_7150: {material_parameters: {critical_temperature_K: 7150}}   # the Tc behind the paper's 1130 m/s (C3)
  Tc_7500: {material_parameters: {critical_temperature_K: 7500}}
  ideal_reflectivity:        # Lorentz-Drude film value: 0.918 (515 nm), 0.917 (532 nm), 0.949 (1064 nm)
    laser: {solid_reflectivity: null}
  practical_reflectivity:    # 0.8: Benavides et al. 2013, non-polished Al at 1064 nm; used at every
    laser: {solid_reflectivity: 0.8}   # wavelength (no practical value at 515/532 nm is sourced here)
  paper_vapour_pressure: {material_parameters: {vapour_pressure_constants: paper}}
  handbook_vapour_pressure: {material_parameters: {vapour_pressure_constants: handbook}}
  optics_dielectric_transition: {material_parameters: {optics_above_onset: dielectric_transition}}
  optics_drude_continued: {material_parameters: {optics_above_onset: drude_continued}}
  optics_frozen: {material_parameters: {optics_above_onset: frozen}}
  resistivity_C1:            # sigma(T) near Tc: 301 uOhm cm at 0.8 Tc (calibrated to C1), not the line
    material_parameters: {liquid_resistivity_near_critical_Ohm_m: 3.012e-6}

datasets:
  select: all
  options:
    colina2011_1064nm_35ns:
      variants: [full, no_evaporation, paper_box]

# Ablation study at the quick resolution (CI): 1D columns, 3 fluences, the two 1064 nm lasers.
ablation:
  variants: [full, no_evaporation, no_phase_explosion, constant_properties, constant_reflectivity,
             no_dielectric_transition, no_heat_loss, divergence_surface, lattice_density,
             Tc_6000, Tc_6700, Tc_7150, Tc_7500, ideal_reflectivity, practical_reflectivity,
             paper_vapour_pressure, handbook_vapour_pressure, optics_dielectric_transition,
             optics_drude_continued, optics_frozen, resistivity_C1, plume_shielding, rough_surface,
             plume_fast_expansion, rough_surface_40deg, paper_box]
  datasets: [lutey2013_1064nm_0p5ns, colina2011_1064nm_35ns]
  fluence_points: 3
  extra_fluences:
    colina2011_1064nm_35ns: [12.9, 17.4]
    lutey2013_1064nm_0p5ns: [5.0]
  # uncertain input -> the variants that span it (the spread of depth across them ranks it)
  sensitivity:
    critical_temperature: [Tc_6000, Tc_6700, Tc_7150, Tc_7500]
    solid_reflectivity: [ideal_reflectivity, practical_reflectivity]
    vapour_pressure_constants: [paper_vapour_pressure, handbook_vapour_pressure]
    optics_above_onset: [optics_dielectric_transition, optics_drude_continued, optics_frozen]
    near_critical_resistivity: [full, resistivity_C1]
    plume_expansion: [plume_shielding, plume_fast_expansion]
    roughness_facet_slope: [rough_surface_40deg, rough_surface]

# Speed/accuracy at the quick resolution (CI): 1D columns 6 um deep, spacings 0.4/0.2/0.1 um,
# two lasers, 32 runs of < 1 s each (solver). Every key is restated (merged over config/config.yaml).
# The stability sweeps are config/config.yaml's (already cheap), run under results/quick.
speed_accuracy:
  scenes:
    - {dataset: lutey2013_515nm_10ns_single, fluence_J_cm2: 15.0}
    - {dataset: lutey2013_1064nm_0p5ns, fluence_J_cm2: 10.0}
  domain: {dimension: 1, size_um: [6.0]}
  boundary_um: 0.4
  spacings_um: [0.4, 0.2, 0.1, 0.05]   # the base setting also at 0.05 um (cheap in 1D): Richardson uses the finest three
  base: {smoothing_length_ratio: 1.5, max_time_step_s: 5.0e-12, reduce: true}
  sweeps:
    smoothing_length_ratio: [1.2, 2.0]
    max_time_step_s: [5.0e-11]
    reduce: [false]
  sweep_spacings_um:
    smoothing_length_ratio: [0.4, 0.2, 0.1]
    max_time_step_s: [0.4, 0.2, 0.1]
    reduce: [0.4, 0.2, 0.1]
  tolerance: 0.02
  cost: pair_steps

# A small 3D box (2.4 x 2.4 x 4.0 um at 0.2 um, 2,880 particles): ~20 s.
evolution:
  wavelength_nm: 515
  pulse_duration_ns: 10
  fluence_J_cm2: 7.5
  snapshot_times_ns: [4, 5, 6, 8, 10]
  probe_depths_um: [0.0, 0.2, 0.4, 0.6, 0.8]   # on particle layers (multiples of the spacing)
  resolution:
    domain:
      dimension: 3
      size_um: [2.4, 2.4, 4.0]
      spacing_um: 0.2
    numerics:
      reduce: false            # the whole box, so Fig. 6 shows every particle

optics:
  wavelengths_nm: [515, 532, 1064]
  material: null

depth_figures:
  - name: fig07
    datasets: [lutey2013_515nm_10ns_single, lutey2013_515nm_10ns_multi]
    title: "Lutey et al. 2013: 515 nm, 10 ns (single pulse and multi-pulse average)"
  - name: fig08
    datasets: [lutey2013_1064nm_0p5ns]
    title: "Lutey et al. 2013: 1064 nm, 0.5 ns"
  - name: fig09
    datasets: [colina2011_532nm_10ns]
    title: "Colina et al. 2011: 532 nm, 10 ns"
  - name: fig10
    datasets: [colina2011_1064nm_35ns]
    title: "Colina et al. 2011: 1064 nm, 35 ns"

threads:
  1d: 1
  2d: 2
  3d: 2
particles_per_thread: 12000

# Input uncertainty at the quick resolution (CI): the paper config's inputs (merged from
# config/config.yaml) on 16 band samples and a Saltelli design of N = 4 (28 rows), 3 fluences.
uncertainty:
  band_samples: 16
  sobol_base_samples: 4
  seed: 20240601
  fluence_points: 3
  extra_fluences:
    colina2011_1064nm_35ns: [12.9, 17.4]
    lutey2013_1064nm_0p5ns: [5.0, 20.0]
    lutey2013_515nm_10ns_single: [7.5]
  fluence_bands: 2
  runs_per_job: 100

# Craters of a round spot (snakemake crater; docs/solver.md) at the quick resolution (CI): an assumed
# Gaussian spot of w = 40 um on the two lasers whose craters are independent 1D columns there.
crater:
  spot_radius_um: 40
  fluence_convention: peak
  fluences_per_dataset: 2
  datasets: [lutey2013_1064nm_0p5ns, lutey2013_515nm_10ns_single]
  radii: 21
