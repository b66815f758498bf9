# Dataset card (format: sphablate/datasets.py). Validate with: sphablate data check
# Measured points go in the CSV named by points_file; add them with
#   sphablate data import-wpd EXPORT.csv --dataset ID    (ID: this card's id below)
format: sphablate-dataset/1
id: colina2011_1064nm_35ns
title: "Colina et al. 2011: 1064 nm Nd:YAG, 35 ns, single pulse"
citation: "Colina M, Molpeceres C, Morales M, Allens-Perkins F, Guadano G, Ocana JL. Laser ablation modelling of aluminium, silver and crystalline silicon for applications in photovoltaic technologies. Surf Eng 2011;27(6):414-23."
doi: null
doi_note: "No DOI is given in the project reference (datasets.md) or in Zhong et al. 2024; left null rather than guessed."
laser: "1064 nm Nd:YAG"
wavelength_nm: 1064
pulse_duration_ns: 35
# fwhm: the stated duration is the pulse's full width at half maximum; window: the Eq. 12 window (the paper's reading)
pulse_duration_definition: fwhm
pulse_duration_note: "35 ns, taken as the FWHM (the convention for a laser's pulse duration: the source read, Zhong et al. 2024, does not say how it is measured)"
pulse_mode: single
fluence_range_J_cm2: [9, 46.5]
source_figure: "Zhong et al. 2024 Fig. 10 (the paper's ref. [23])"
target: "Aluminium"
surface: "Roughness 0.7 um (Zhong et al. 2024, Sec. 4); the simulated target is smooth except in the ablation variant rough_surface."
# The target's roughness [um], as the source states it (Zhong et al. 2024, Sec. 4; taken as Ra); null: not stated.
surface_roughness_um: 0.7
depth_measurement: "Not stated in Zhong et al. 2024 (the only source read for this card); to be filled in from the original paper."
notes: "Single pulse. Fig. 10 also shows the model without evaporation (green squares)."
# Solid reflectivity override for the simulation (null: the material's value at this wavelength).
solid_reflectivity: null
# Axis units of the source figure, used by import-wpd (check them when digitising).
figure_units: {fluence: J/cm2, depth: um}
# Sanity bounds [um] for imported depths: a guard against axis/unit slips, not data.
accept_depth_um: [0, 10]
points_file: colina2011_1064nm_35ns.csv
# 'awaiting digitisation' (CSV holds the header only) | 'digitised' | 'synthetic'
points: awaiting digitisation
