# The regression net (tests/test_regression.py): small scenes, one per regime of the paper study,
# whose summaries are committed in reference.csv. A physics or numerics edit that moves any of
# them beyond the tolerances fails the test; regenerate on purpose with
#   python scripts/regression_reference.py --update
# which prints the old and new numbers side by side. Each entry: name -> scene overrides.
c515_10ns_7p5: {laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 7.5},
                domain: {dimension: 1, size_um: [6.0]}}
c515_10ns_25: {laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 25},
               domain: {dimension: 1, size_um: [8.0]}}
c532_10ns_15: {laser: {wavelength_nm: 532, pulse_duration_ns: 10, fluence_J_cm2: 15},
               domain: {dimension: 1, size_um: [8.0]}}
c1064_0p5ns_10: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 10},
                 domain: {dimension: 1, size_um: [6.0]}}
c1064_35ns_17p4: {laser: {wavelength_nm: 1064, pulse_duration_ns: 35, fluence_J_cm2: 17.4},
                  domain: {dimension: 1, size_um: [8.0]}}
c1064_35ns_46p5_no_evaporation: {laser: {wavelength_nm: 1064, pulse_duration_ns: 35, fluence_J_cm2: 46.5},
                                 domain: {dimension: 1, size_um: [8.0]}, physics: {evaporation: false}}
c515_10ns_15_box: {laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 15},
                   domain: {dimension: 3, size_um: [1.6, 1.6, 4.0]}}
c1064_0p5ns_20_calibrated_0p1um: {material: aluminium_zhong2024_calibrated,
                                  laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 20},
                                  domain: {dimension: 1, size_um: [4.0], spacing_um: 0.1, boundary_layers: 4}}
# the paper's literal reading of the dielectric transition (each particle's k, harmonic mean)
c515_10ns_25_paper_pairs: {laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 25},
                           domain: {dimension: 1, size_um: [8.0]}, physics: {dielectric_transition_pairs: particle}}
# the other surface rule on a mirrored quarter box, and a diffusion-limited fine column
box_divergence_mirrored: {laser: {wavelength_nm: 532, pulse_duration_ns: 2, fluence_J_cm2: 8},
                          domain: {dimension: 3, size_um: [2.4, 2.4, 2.0]}, numerics: {surface_detection: divergence}}
column_diffusion_limited: {laser: {fluence_J_cm2: 25, pulse_duration_ns: 2},
                           domain: {dimension: 1, size_um: [4.0], spacing_um: 0.05, boundary_layers: 8}}
# the optional free-surface, absorption and surface-temperature readings
c515_10ns_25_mirror_beer_extrapolated: {laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 25},
                                        domain: {dimension: 1, size_um: [8.0]},
                                        numerics: {free_surface: mirror, laser_absorption: beer_lambert,
                                                   surface_temperature: extrapolated}}
# a Gaussian spot on a mirrored 3D box, and a train of two pulses 5 ns apart (residual heat carried over)
gaussian_box_3d: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 20, spatial_profile: gaussian,
                          spot_radius_um: 1.5},
                  domain: {dimension: 3, size_um: [6.4, 6.4, 3.2], spacing_um: 0.4}, numerics: {crater_model: 3d}}
train_two_pulses: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 8, pulses: 2,
                           repetition_rate_kHz: 200000},
                   domain: {dimension: 1, size_um: [4.0]}, numerics: {max_time_step_between_pulses_s: 1.0e-9}}
# what the paper leaves out: shielding by the removed material, a rough target (40-degree facets)
c515_10ns_25_plume_shielding: {laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 25},
                               domain: {dimension: 1, size_um: [8.0]}, physics: {plume_shielding: true}}
c1064_35ns_17p4_rough: {laser: {wavelength_nm: 1064, pulse_duration_ns: 35, fluence_J_cm2: 17.4},
                        domain: {dimension: 1, size_um: [8.0]},
                        physics: {surface_roughness_um: 0.7, roughness_spacing_um: 6.67}}
# the paper's literal ejection rule at 0.5 ns (the default holds the surface at the front's 0.91 Tc), and the held
# front at a converged spacing
c1064_0p5ns_10_paper_rule: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 10},
                            domain: {dimension: 1, size_um: [6.0]}, numerics: {phase_explosion_front: particle}}
c1064_0p5ns_20_held_0p025um: {laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 20},
                              domain: {dimension: 1, size_um: [6.0], spacing_um: 0.025, boundary_layers: 16}}
