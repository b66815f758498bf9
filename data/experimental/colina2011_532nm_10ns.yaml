# Dataset card (format: sphablate/datasets.py). Validate with: sphablate data check
# Measured points go in the CSV named by points_file; add them with
#   sphablate data import-wpd EXPORT.csv --dataset ID    (ID: this card's id below)
format: sphablate-dataset/1
id: colina2011_532nm_10ns
title: "Colina et al. 2011: 532 nm Nd:YVO4, 10 ns, single pulse"
citation: "Colina M, Molpeceres C, Morales M, Allens-Perkins F, Guadano G, Ocana JL. Laser ablation modelling of aluminium, silver and crystalline silicon for applications in photovoltaic technologies. Surf Eng 2011;27(6):414-23."
doi: null
doi_note: "No DOI is given in the project reference (datasets.md) or in Zhong et al. 2024; left null rather than guessed."
laser: "532 nm Nd:YVO4"
wavelength_nm: 532
pulse_duration_ns: 10
# fwhm: the stated duration is the pulse's full width at half maximum; window: the Eq. 12 window (the paper's reading)
pulse_duration_definition: fwhm
pulse_duration_note: "10 ns, taken as the FWHM (the convention for a laser's pulse duration: the source read, Zhong et al. 2024, does not say how it is measured)"
pulse_mode: single
fluence_range_J_cm2: [8.7, 21.1]
source_figure: "Zhong et al. 2024 Fig. 9 (the paper's ref. [23])"
target: "Aluminium"
surface: "Not stated for this set in Zhong et al. 2024 (the 1064 nm set reports a roughness of 0.7 um)."
depth_measurement: "Not stated in Zhong et al. 2024 (the only source read for this card); to be filled in from the original paper."
notes: "Single pulse."
# Solid reflectivity override for the simulation (null: the material's value at this wavelength).
solid_reflectivity: null
# Axis units of the source figure, used by import-wpd (check them when digitising).
figure_units: {fluence: J/cm2, depth: um}
# Sanity bounds [um] for imported depths: a guard against axis/unit slips, not data.
accept_depth_um: [0, 10]
points_file: colina2011_532nm_10ns.csv
# 'awaiting digitisation' (CSV holds the header only) | 'digitised' | 'synthetic'
points: awaiting digitisation
