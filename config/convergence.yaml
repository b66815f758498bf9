# The convergence check of the model's readings (docs/solver.md, Convergence): six scenes in 1D
# columns 8 um deep (sinks 0.4 um) at 0.4 ... 0.025 um, the default model and the paper's literal
# reading of the dielectric transition. Run with the speed/accuracy machinery:
#   snakemake speed_accuracy --cores 2 --configfile config/convergence.yaml
# -> results/convergence/speed_accuracy.nc, reports/convergence/speed_accuracy.html (orders,
# Richardson depths, GCI per scene). 50 runs; measured time in docs/solver.md.
study: convergence
speed_accuracy:
  scenes:
    - {name: c515_10ns_25, dataset: lutey2013_515nm_10ns_single, fluence_J_cm2: 25}
    - {name: c515_10ns_25_no_dielectric, dataset: lutey2013_515nm_10ns_single, fluence_J_cm2: 25,
       scene: {physics: {dielectric_transition: false}}}
    - {name: c1064_0p5ns_10, dataset: lutey2013_1064nm_0p5ns, fluence_J_cm2: 10}
    - {name: c1064_35ns_46p5, dataset: colina2011_1064nm_35ns, fluence_J_cm2: 46.5}
    - {name: c1064_35ns_46p5_no_dielectric, dataset: colina2011_1064nm_35ns, fluence_J_cm2: 46.5,
       scene: {physics: {dielectric_transition: false}}}
    - {name: c532_10ns_15, dataset: colina2011_532nm_10ns, fluence_J_cm2: 15}
    - {name: c515_10ns_25_paper_pairs, dataset: lutey2013_515nm_10ns_single, fluence_J_cm2: 25,
       scene: {physics: {dielectric_transition_pairs: particle}}}
    - {name: c1064_0p5ns_10_paper_pairs, dataset: lutey2013_1064nm_0p5ns, fluence_J_cm2: 10,
       scene: {physics: {dielectric_transition_pairs: particle}}}
    - {name: c1064_35ns_46p5_paper_pairs, dataset: colina2011_1064nm_35ns, fluence_J_cm2: 46.5,
       scene: {physics: {dielectric_transition_pairs: particle}}}
    - {name: c532_10ns_15_paper_pairs, dataset: colina2011_532nm_10ns, fluence_J_cm2: 15,
       scene: {physics: {dielectric_transition_pairs: particle}}}
  domain: {dimension: 1, size_um: [8.0]}
  spacings_um: [0.4, 0.2, 0.1, 0.05, 0.025]
  # a --configfile is merged over config/config.yaml key by key: the base values here leave no sweep
  sweeps: {smoothing_length_ratio: [1.5], max_time_step_s: [5.0e-12], reduce: [true]}
