# The paper study (Zhong et al. 2024, Sec. 4): the default config of the workflow.
#   snakemake --cores N            (see docs/workflow.md; this study is large: hours on 2 cores)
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
scene:
  material: aluminium

# The paper's resolution: 3D, 4.8 x 4.8 x 10.4 um box at 0.2 um (29,952 particles).
# dimension auto: the solver simulates the smallest equivalent model (a quarter box by mirror
# symmetry, a 1D column where the cold sides cannot reach the axis, no untouched depth) and
# records what it chose in each run's `reduction` attribute; numerics.reduce: false disables it.
resolution:
  domain:
    dimension: auto
    size_um: [4.8, 4.8, 10.4]
    spacing_um: 0.2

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

datasets:
  select: all
  options:
    colina2011_1064nm_35ns:
      variants: [full, no_evaporation]

# Figs 5-6: one run with temperature probes and particle snapshots.
evolution:
  wavelength_nm: 515
  pulse_duration_ns: 10
  fluence_J_cm2: 7.5
  snapshot_times_ns: [4, 5, 6, 8, 10]
  probe_depths_um: [0.0, 0.2, 0.4, 0.6, 0.8]   # on particle layers (multiples of the spacing)
  resolution: null           # null: the study resolution above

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

# numba threads of one run, by domain dimension (Snakemake caps them at --cores).
threads:
  1d: 1
  2d: 2
  3d: 2
