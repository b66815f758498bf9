# The quick study: the same DAG as config/config.yaml on coarse, cheap scenes (CI).
#   snakemake --cores 2 --configfile config/quick.yaml
# This file is merged over config/config.yaml, so every key that differs is restated here.

study: quick
datasets_dir: data/experimental
numba_cache_dir: .numba_cache
scene:
  material: aluminium

# 1D columns 6 um deep at 0.2 um: ~10 s per run.
resolution:
  domain:
    dimension: 1
    size_um: [6.0]
    spacing_um: 0.2

fluence_points: 3
include_measured_fluences: true

variants:
  full: {}
  no_evaporation:
    physics:
      evaporation: false

datasets:
  select: all
  options:
    colina2011_1064nm_35ns:
      variants: [full, no_evaporation]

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
