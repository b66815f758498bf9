# The small study of tests/test_slurm.py, merged over config/quick.yaml:
#   snakemake --configfile config/quick.yaml tests/slurm/study.yaml -- results/slurmtest/depths.nc
# One dataset of the quick study: the 35 ns set, the predictions of both variants (1D columns refined
# until converged, a few seconds each) at the two ends of its fluence range: 4 runs into depths.nc;
# plus the 3D evolution run on 2 numba threads (a 2-CPU SLURM job). 5 simulate jobs and 1 depths job.
study: slurmtest
datasets:
  select: [colina2011_1064nm_35ns]
  options:
    colina2011_1064nm_35ns:
      variants: [full, no_evaporation]
fluence_points: 2
depth_figures:
  - name: fig10
    datasets: [colina2011_1064nm_35ns]
    title: "Colina et al. 2011: 1064 nm, 35 ns"
# the 2,880-particle quick evolution box gets 2 threads (a 2-CPU job): one thread per 1,000 particles
particles_per_thread: 1000
