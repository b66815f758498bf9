# Dataset card (format: sphablate/datasets.py). Validate with: sphablate data check
# Measured points go in the CSV named by points_file; add them with
#   sphablate data import-wpd EXPORT.csv --dataset ID    (ID: this card's id below)
format: sphablate-dataset/1
id: lutey2013_515nm_10ns_single
title: "Lutey et al. 2013: 515 nm, 10 ns, single pulse (high scan speed)"
citation: "Lutey AH, Sozzi M, Carmignato S, Selleri S, Cucinotta A, Molari PG. Nanosecond and sub-nanosecond pulsed laser ablation of thin single and multi-layer packaging films. Appl Surf Sci 2013;285:300-8."
doi: 10.1016/j.apsusc.2013.08.054
doi_note: null
laser: "515 nm, nanosecond pulsed"
wavelength_nm: 515
pulse_duration_ns: 10
# fwhm: the stated duration is the pulse's full width at half maximum; window: the Eq. 12 window (the paper's reading)
pulse_duration_definition: fwhm
pulse_duration_note: "10-12.5 ns reported; 10 ns simulated (as in Zhong et al. 2024), taken as the FWHM (the convention for a laser's pulse duration: the sources read do not say how it is measured)"
pulse_mode: single
fluence_range_J_cm2: [5, 35]
source_figure: "Zhong et al. 2024 Fig. 7, triangles (the paper's ref. [22])"
target: "Aluminium films 20-50 um thick (packaging films)"
surface: "Not stated in Zhong et al. 2024."
depth_measurement: "Not stated in Zhong et al. 2024 (the only source read for this card); to be filled in from the original paper."
notes: "High scan speed, no pulse overlap: true single-pulse craters."
# Solid reflectivity override for the simulation (null: the material's value at this wavelength).
solid_reflectivity: null
# Axis units of the source figure, used by import-wpd (check them when digitising).
figure_units: {fluence: J/cm2, depth: um}
# Sanity bounds [um] for imported depths: a guard against axis/unit slips, not data.
accept_depth_um: [0, 10]
points_file: lutey2013_515nm_10ns_single.csv
# 'awaiting digitisation' (CSV holds the header only) | 'digitised' | 'synthetic'
points: awaiting digitisation
