# The quick study: the same DAG as config/config.yaml on coarse, cheap scenes (CI).
#   snakemake --cores 2 --configfile config/quick.yaml
# This file is merged over config/config.yaml as Snakemake merges a --configfile (mappings key by key, lists and
# values replaced), so it holds only what differs (tests/test_workflow.py checks that it restates nothing).

study: quick
fluence_points: 3

# The predictions converge to 5 % instead of 2 % (numerics.depth_tolerance) and refine to 0.025 um at the finest
# (numerics.finest_spacing_um), converged or not: at 2 % 1064 nm / 35 ns / 17.4 J/cm2 went to 0.0125 um and its
# uncertainty job, 65 columns at that spacing, took 28 min of a CI run; the quick ablation's divergence_surface at
# 35 ns / 27.75 J/cm2, whose sequence has order 0.3, went on to 0.00625 um (a 78 ns window in a 34 um column).
scene:
  numerics:
    depth_tolerance: 0.05
    finest_spacing_um: 0.025

# Ablation study at the quick resolution (CI): 1D columns, 3 fluences, the two 1064 nm lasers.
ablation:
  datasets: [lutey2013_1064nm_0p5ns, colina2011_1064nm_35ns]
  fluence_points: 3
  extra_fluences:
    colina2011_1064nm_35ns: [12.9, 17.4]

# Speed/accuracy at the quick resolution (CI): 1D columns 6 um deep, spacings 0.4/0.2/0.1 um,
# two lasers, 32 runs of < 1 s each (solver). The stability sweeps are config/config.yaml's (already
# cheap), run under results/quick.
speed_accuracy:
  scenes:
    - {dataset: lutey2013_515nm_10ns_single, fluence_J_cm2: 15.0}
    - {dataset: lutey2013_1064nm_0p5ns, fluence_J_cm2: 10.0}
  domain: {dimension: 1, size_um: [6.0]}
  spacings_um: [0.4, 0.2, 0.1, 0.05]   # the base setting also at 0.05 um (cheap in 1D): Richardson uses the finest three
  sweeps:
    max_time_step_s: [5.0e-11]
  sweep_spacings_um:
    smoothing_length_ratio: [0.4, 0.2, 0.1]
    max_time_step_s: [0.4, 0.2, 0.1]
    reduce: [0.4, 0.2, 0.1]

# A small 3D box (2.4 x 2.4 x 4.0 um at 0.2 um, 2,880 particles): ~20 s.
evolution:
  resolution:
    domain:
      size_um: [2.4, 2.4, 4.0]

# Input uncertainty at the quick resolution (CI): the paper config's inputs on 16 band samples and a
# Saltelli design of N = 4 (28 rows), 3 fluences.
uncertainty:
  band_samples: 16
  sobol_base_samples: 4
  fluence_points: 3
  runs_per_job: 100

# Craters of a round spot (snakemake crater; docs/solver.md) at the quick resolution (CI): an assumed
# Gaussian spot of w = 40 um on the two lasers whose craters are independent 1D columns there.
crater:
  fluences_per_dataset: 2
  datasets: [lutey2013_1064nm_0p5ns, lutey2013_515nm_10ns_single]
  radii: 21
