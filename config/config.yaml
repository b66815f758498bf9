# The paper study (Zhong et al. 2024, Sec. 4): the default config of the workflow.
#   snakemake --cores 2            (see docs/workflow.md; minutes on 2 cores: README, Performance)
# Schema: workflow/schemas/config.schema.yaml.  A --configfile given on the command line is
# merged over this file, so config/quick.yaml restates every key it changes.

study: paper

# Dataset cards (*.yaml) and their points files. Every card here is in the study unless
# datasets.select lists ids: adding a dataset is one card plus one CSV.
datasets_dir: data/experimental

# Shared numba cache for every run (SPHABLATE_CACHE_DIR; kernels keyed by a digest of the
# sphablate sources): compilation is paid once.
numba_cache_dir: .numba_cache

# Scene overrides for every run (see `sphablate scene --defaults`).
# The step cap the speed/accuracy study recommends (docs/speed_accuracy.md): at 0.2 um, 5e-11 s
# against the paper's 5e-12 s moves the four scenes' depths by 0.00-0.2 % and takes 1.5-6x fewer
# steps (the 30 K and diffusion limits still bind where heating is fast); a scene's default stays
# the paper's 5e-12 s.
scene:
  material: aluminium
  numerics:
    max_time_step_s: 5.0e-11

# Every variant below is a prediction (sphablate predict, docs/solver.md "The prediction"): the
# crater-centre depth for the card's beam -- a 1D column without side walls for a flat spot --
# in a column deep enough for its sink to be irrelevant, refined from 0.2 um until the finest three
# depths establish an order of convergence and bound the error within 2 % (numerics.depth_tolerance);
# its discretisation error is that bound (the grid convergence index), its pulse the card's. Readings are scenes run as given: the paper's
# literal box, its own curve on Figs 7-10 and its own rows in metrics.csv.
readings:
  paper_box:                 # the paper's 4.8 x 4.8 x 10.4 um box at 0.2 um with 300 K sides and bottom, its rule
    laser:                   # and its pulse: the stated duration as the Eq. 12 window (I_max = 2.154 F / tau, C4)
      pulse_duration_definition: window
    domain:
      dimension: 3
      size_um: [4.8, 4.8, 10.4]
      spacing_um: 0.2
    numerics:
      phase_explosion_front: particle

# Fluences per dataset, evenly spaced over the card's fluence range; every fluence with a
# measured point is added (so the metrics compare simulations at the measured fluences).
fluence_points: 8
include_measured_fluences: true

# Variants: name -> scene overrides. 'full' is the model as configured.
variants:
  full: {}
  no_evaporation:            # Fig. 10's green squares: phase explosion the only removal
    physics:
      evaporation: false
  window_pulse:              # the paper's pulse reading: the stated duration as the Eq. 12 window, not its FWHM
    laser: {pulse_duration_definition: window}   # (not run by default: add it to a dataset's or the ablation's list)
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
  # the plume's electron-neutral absorption Q: the single value 1e-36 cm5 is an order of magnitude taken by
  # plume models, not a measurement; a decade either side spans the estimates (docs/material_model.md)
  plume_absorption_low:      # shielding with Q = 1e-37 cm5
    physics: {plume_shielding: true}
    material_parameters: {electron_neutral_absorption_cross_section_m5: 1.0e-47}
  plume_absorption_high:     # shielding with Q = 1e-35 cm5
    physics: {plume_shielding: true}
    material_parameters: {electron_neutral_absorption_cross_section_m5: 1.0e-45}
  # the droplets' size: the Rayleigh limit (null) is for droplets far below the wavelength; Mie spheres of
  # 200 nm and 1 um attenuate more or less per kg, by wavelength (docs/solver.md, "Plume shielding")
  plume_droplets_200nm:      # shielding with droplets of 200 nm radius
    physics: {plume_shielding: true}
    material_parameters: {droplet_radius_nm: 200.0}
  plume_droplets_1um:        # shielding with droplets of 1 um radius
    physics: {plume_shielding: true}
    material_parameters: {droplet_radius_nm: 1000.0}
  shielded_rough:            # both omissions on: the plume and Colina et al.'s 0.7 um roughness (every dataset)
    physics: {plume_shielding: true, surface_roughness_um: 0.7}
  rough_surface_35deg:       # 0.7 um with RSm = 8.0 um: 35-degree facets, 32 % of rays reflected twice
    physics: {surface_roughness_um: 0.7, roughness_spacing_um: 8.0}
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

# Each dataset runs the full model's prediction and every reading unless its options list others.
datasets:
  select: all
  options:
    colina2011_1064nm_35ns:
      variants: [full, no_evaporation, paper_box]

# Ablation study: `snakemake ablation_study` -> reports/<study>/ablation_study.html.
# Not part of `snakemake` (all): every variant on every dataset below (999 runs; 777 of an earlier design took
# 13 min 52 s on 2 cores from empty results and numba cache). Runs with the main study's scene are shared. See
# docs/ablation.md.
ablation:
  variants: [full, no_evaporation, no_phase_explosion, constant_properties, constant_reflectivity,
             no_dielectric_transition, no_heat_loss, divergence_surface, lattice_density,
             Tc_6000, Tc_6700, Tc_7150, Tc_7500, ideal_reflectivity, practical_reflectivity,
             paper_vapour_pressure, handbook_vapour_pressure, optics_dielectric_transition,
             optics_drude_continued, optics_frozen, resistivity_C1, plume_shielding, rough_surface,
             plume_fast_expansion, rough_surface_40deg, plume_absorption_low, plume_absorption_high,
             plume_droplets_200nm, plume_droplets_1um, rough_surface_35deg, paper_box]
  # the four lasers (Lutey's multi-pulse set shares the 515 nm single-pulse runs)
  datasets: [lutey2013_515nm_10ns_single, lutey2013_1064nm_0p5ns, colina2011_532nm_10ns,
             colina2011_1064nm_35ns]
  fluence_points: 8          # = the study's fluence_points, so full/no_evaporation runs are shared
  extra_fluences:            # added per dataset: C5's 12.9 / 17.4 J/cm2 and a finer onset grid
    colina2011_1064nm_35ns: [11.0, 12.9, 16.0, 17.4]
    lutey2013_1064nm_0p5ns: [5.0]      # C7: 5-20 J/cm2
  # uncertain input -> the variants that span it (the spread of depth across them ranks it)
  sensitivity:
    critical_temperature: [Tc_6000, Tc_6700, Tc_7150, Tc_7500]
    solid_reflectivity: [ideal_reflectivity, practical_reflectivity]
    vapour_pressure_constants: [paper_vapour_pressure, handbook_vapour_pressure]
    optics_above_onset: [optics_dielectric_transition, optics_drude_continued, optics_frozen]
    near_critical_resistivity: [full, resistivity_C1]
    plume_expansion: [plume_shielding, plume_fast_expansion]
    plume_absorption_coefficient: [plume_absorption_low, plume_shielding, plume_absorption_high]
    droplet_radius: [plume_shielding, plume_droplets_200nm, plume_droplets_1um]
    roughness_facet_slope: [rough_surface_35deg, rough_surface_40deg, rough_surface]

# Threshold cards (kind: threshold in datasets_dir; docs/workflow.md, "Threshold cards"): the model's
# onset of phase explosion (or of a crater as deep as the source detects) for each card, by a
# fluence bisection to 1 % repeated over the prediction's spacings until it settles, against the
# measured onset: results/<study>/thresholds.nc, rows of metrics.csv and the thresholds figure
# (in the default target whenever a card exists; none of a measurement does yet).
thresholds:
  datasets: all
  variant: full
  relative_resolution: 0.01

# Craters of a round spot (snakemake --cores 2 crater; docs/solver.md, "Round spots"): each dataset's
# fluences as the peak fluences of a Gaussian spot. The cards do not state the experiments' spots, so
# the spot is an assumption (w = 40 um, named in every figure); at 40 um every dataset's crater is
# independent 1D columns (the diffusion length is at most 0.21 w / 4, at 35 ns), 16 per run.
crater:
  spot_radius_um: 40
  fluence_convention: peak
  fluences_per_dataset: 6
  datasets: all
  radii: 31

# Input uncertainty (docs/uncertainty.md): `snakemake uncertainty` -> results/<study>/uncertainty.nc and
# reports/<study>/uncertainty.html (Sobol' indices, claims across the band); with this section Figs 7-10
# draw the 5-95 % band and metrics.csv scores it. The inputs the paper does not give, each with the
# source of its range; adding one is an entry here (a scene key or material_parameters key).
uncertainty:
  band_samples: 128          # scrambled Sobol' points (scipy.stats.qmc) for the band; a power of 2
  sobol_base_samples: 32     # Saltelli N (SALib): N (D + 2) more runs for first-order and total indices
  seed: 20240601
  fluence_points: 5          # per dataset, over its card's range; plus the measured fluences and:
  extra_fluences:            # the fluences of the claims C5 (12.9/17.4), C7 (5-20) and C8 (7.5)
    colina2011_1064nm_35ns: [12.9, 17.4]
    lutey2013_1064nm_0p5ns: [5.0, 20.0]
    lutey2013_515nm_10ns_single: [7.5]
  fluence_bands: 2           # Sobol' indices also of the mean depth over the low and the high half
  runs_per_job: 200          # runs per workflow job (one process; the unit of resumption)
  inputs:
    critical_temperature:
      key: material_parameters.critical_temperature_K
      distribution: {name: truncnorm, mean: 6700, sd: 400, lower: 5900, upper: 7500}
      source: "Morel, Bultel, Cheron, Int. J. Thermophys. 30 (2009) 1853: 6700 +/- 800 K, read as +/- 2 sd, truncated there"
    vapour_pressure:         # lg P = A0 - B0/T: a uniform mix of the constants is a log-uniform P(T)
      mix:
        material_parameters.vapour_pressure_A0_paper: [10.682, 11.79]
        material_parameters.vapour_pressure_B0_paper_K: [15805.0, 15940.0]
      set: {material_parameters.vapour_pressure_constants: paper}
      distribution: {name: uniform, lower: 0.0, upper: 1.0}
      source: "between the handbook fit (0: data/reference/al_vapour_pressure_points.csv) and the constants Zhong et al. 2024 print in Eq. 16 (1)"
    near_critical_resistivity:
      key: material_parameters.liquid_resistivity_near_critical_Ohm_m
      distribution: {name: uniform, lower: 0.887e-6, upper: 3.012e-6}
      source: "between the measured liquid line continued to 0.8 Tc (89 uOhm cm at Tc = 6700 K) and the value that reproduces the paper's C1 (301 uOhm cm, scripts/calibrate_to_paper.py)"
    solid_reflectivity:
      key: laser.solid_reflectivity
      distribution: {name: uniform, lower: 0.8, upper: material}
      source: "between 0.8 (Benavides et al., Opt. Express 21 (2013) 13068: non-polished Al at 1064 nm; a bound at 515/532 nm) and the material's Lorentz-Drude film value at each wavelength"
    optics_above_onset:
      key: material_parameters.optics_above_onset
      distribution: {name: categorical, values: [dielectric_transition, drude_continued, frozen]}
      source: "the paper's Eq. 19 is missing: the three readings of docs/material_model.md, equally likely"

# Speed/accuracy trade: `snakemake speed_accuracy` -> results/<study>/speed_accuracy.nc,
# reports/<study>/speed_accuracy.html. Not part of `snakemake` (all). One representative scene per
# laser; every spacing with the base setting, then one setting changed at a time. The geometry is
# the paper's box at every spacing (sinks boundary_um thick): 0.3 um is left out, it divides neither
# 10.4 um nor the 0.4 um sinks and is not on the ratio-2 sequence Richardson needs. Unreduced runs
# (reduce: false, the full box) only at 0.4/0.2 um: at 0.1 um the full box is 239,616 particles.
# 68 runs. See docs/speed_accuracy.md.
speed_accuracy:
  scenes:                    # a list: a --configfile replaces it whole
    - {dataset: lutey2013_515nm_10ns_single, fluence_J_cm2: 7.5}
    - {dataset: lutey2013_1064nm_0p5ns, fluence_J_cm2: 10.0}
    - {dataset: colina2011_532nm_10ns, fluence_J_cm2: 15.0}
    - {dataset: colina2011_1064nm_35ns, fluence_J_cm2: 17.4}
  domain: {dimension: auto, size_um: [4.8, 4.8, 10.4]}
  boundary_um: 0.4           # sink thickness; boundary_layers = boundary_um / spacing
  spacings_um: [0.4, 0.2, 0.1]
  base: {smoothing_length_ratio: 1.5, max_time_step_s: 5.0e-12, reduce: true}
  sweeps:                    # one setting changed at a time, at every spacing
    smoothing_length_ratio: [1.2, 2.0]
    max_time_step_s: [2.0e-11, 5.0e-11]
    reduce: [false]
  sweep_spacings_um:         # a sweep at fewer spacings (cost)
    reduce: [0.4, 0.2]
  tolerance: 0.02            # recommendation: the cheapest point within 2 % of the reference depth
  cost: pair_steps           # "cheapest" by neighbour pairs x steps (machine-independent) or wall_time_s

# Stability at the corners (docs/speed_accuracy.md): `snakemake stability` -> results/<study>/stability.csv,
# reports/<study>/stability.html. Cheap scenes (1D columns, one small 2D slab and 3D box), the
# same in the quick study. Every run: finite, |energy_balance_error| < energy_tolerance, no
# particle in the target above Tc + max_temperature_change_K; depth non-decreasing along each
# sweep; expect_zero_depth: nothing removed at all. role diffusion*: the explicit-conduction cost
# where k = 2000 W/(m K) above 0.8 Tc limits the step (with / without the dielectric transition).
stability:
  energy_tolerance: 1.0e-9
  sweeps:
    - name: short_pulse_0p5ns          # 0.5 ns at 20 J/cm2 and far beyond (100 J/cm2: ~430 GW/cm2)
      scene: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5}, domain: {dimension: 1, size_um: [24.0], spacing_um: 0.2}}
      fluences_J_cm2: [1.0, 10.0, 20.0, 100.0]
    - name: long_pulse_35ns            # 35 ns up to 46.5 J/cm2
      scene: {laser: {wavelength_nm: 1064, pulse_duration_ns: 35}, domain: {dimension: 1, size_um: [12.0], spacing_um: 0.2}}
      fluences_J_cm2: [9.0, 20.0, 46.5]
    - name: below_threshold_1d
      scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 1, size_um: [6.0], spacing_um: 0.2}}
      fluences_J_cm2: [0.1, 0.5]
      expect_zero_depth: true
    - name: below_threshold_2d
      scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 2, size_um: [2.0, 3.0], spacing_um: 0.2}}
      fluences_J_cm2: [0.5]
      expect_zero_depth: true
    - name: below_threshold_3d
      scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 3, size_um: [1.6, 1.6, 2.0], spacing_um: 0.2}}
      fluences_J_cm2: [0.5]
      expect_zero_depth: true
    - name: max_dt_10x                 # 10x the default maximum time step (5e-12 s)
      scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 1, size_um: [6.0], spacing_um: 0.2}, numerics: {max_time_step_s: 5.0e-11}}
      fluences_J_cm2: [2.0, 7.5, 15.0]
    - name: coarsest_0p4um
      scene: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5}, domain: {dimension: 1, size_um: [6.0], spacing_um: 0.4, boundary_layers: 1}}
      fluences_J_cm2: [5.0, 20.0]
    - name: finest_0p05um
      scene: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5}, domain: {dimension: 1, size_um: [3.0], spacing_um: 0.05, boundary_layers: 8}}
      fluences_J_cm2: [5.0, 20.0]
    - name: slab_2d
      scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 2, size_um: [2.0, 4.0], spacing_um: 0.2}}
      fluences_J_cm2: [2.0, 15.0]
    - name: box_3d
      scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 3, size_um: [1.6, 1.6, 4.0], spacing_um: 0.2}}
      fluences_J_cm2: [2.0, 15.0]
    - {name: diffusion_0p2um, role: diffusion, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 1, size_um: [8.0], spacing_um: 0.2}}}
    - {name: diffusion_0p1um, role: diffusion, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 1, size_um: [8.0], spacing_um: 0.1, boundary_layers: 4}}}
    - {name: diffusion_0p05um, role: diffusion, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 1, size_um: [8.0], spacing_um: 0.05, boundary_layers: 8}}}
    - {name: diffusion_0p2um_no_dielectric, role: diffusion_reference, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, physics: {dielectric_transition: false}, domain: {dimension: 1, size_um: [8.0], spacing_um: 0.2}}}
    - {name: diffusion_0p1um_no_dielectric, role: diffusion_reference, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, physics: {dielectric_transition: false}, domain: {dimension: 1, size_um: [8.0], spacing_um: 0.1, boundary_layers: 4}}}
    - {name: diffusion_0p05um_no_dielectric, role: diffusion_reference, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, physics: {dielectric_transition: false}, domain: {dimension: 1, size_um: [8.0], spacing_um: 0.05, boundary_layers: 8}}}
    - {name: diffusion_3d_0p1um, role: diffusion, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, domain: {dimension: 3, size_um: [1.6, 1.6, 4.0], spacing_um: 0.1, boundary_layers: 4}}}
    - {name: diffusion_3d_0p1um_no_dielectric, role: diffusion_reference, fluences_J_cm2: [25.0],
       scene: {laser: {wavelength_nm: 515, pulse_duration_ns: 10}, physics: {dielectric_transition: false}, domain: {dimension: 3, size_um: [1.6, 1.6, 4.0], spacing_um: 0.1, boundary_layers: 4}}}

# Figs 5-6: one run with temperature probes and particle snapshots.
evolution:
  wavelength_nm: 515
  pulse_duration_ns: 10
  fluence_J_cm2: 7.5
  snapshot_times_ns: [4, 5, 6, 8, 10]
  probe_depths_um: [0.0, 0.2, 0.4, 0.6, 0.8]   # on particle layers (multiples of the spacing)
  # the paper's pulse reading (the 10 ns as the Eq. 12 window, peak at 5 ns), as its Figs 5-6 show it
  scene: {laser: {pulse_duration_definition: window}}
  # the paper's whole 3D box, unreduced, so Fig. 6 shows every particle (~20 s)
  resolution:
    domain:
      dimension: 3
      size_um: [4.8, 4.8, 10.4]
      spacing_um: 0.2
    numerics:
      reduce: false

# Figs 3-4: optical properties over temperature.
optics:
  wavelengths_nm: [515, 532, 1064]
  material: null             # null: the scene material above

# Figs 7-10: depth against fluence.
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

# numba threads of one run: one per particles_per_thread simulated particles, at most threads[dim]
# (Snakemake caps them at --cores). At --cores 2 two single-threaded runs side by side beat one
# run on two threads unless the box is large; a 2-thread run also loses 3x when another process
# wants a core (benchmarks/bench_threads_under_load.py, docs/solver.md).
threads:
  1d: 1
  2d: 2
  3d: 2
particles_per_thread: 12000
