# SYNTHETIC TEST DATASET -- NOT A MEASUREMENT.
# Made-up points used only by tests/test_workflow.py to check that a new card reaches
# depths.nc and metrics.csv. Never copy this into data/experimental/.
format: sphablate-dataset/1
id: synthetic_test_515nm_10ns
title: "SYNTHETIC test dataset (not measured): 515 nm, 10 ns"
citation: "SYNTHETIC: no source. Invented for the sphablate test suite."
doi: null
doi_note: "Synthetic test data: there is no publication."
source_figure: "none (synthetic)"
wavelength_nm: 515
pulse_duration_ns: 10
pulse_mode: single
fluence_range_J_cm2: [6.0, 9.0]
target: "none (synthetic)"
surface: "none (synthetic)"
depth_measurement: "none (synthetic)"
solid_reflectivity: null
figure_units: {fluence: J/cm2, depth: um}
accept_depth_um: [0, 10]
synthetic: true
points_file: synthetic_test_515nm_10ns.csv
points: synthetic
