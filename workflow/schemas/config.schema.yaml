$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  sphablate study config (config/config.yaml, config/quick.yaml). Checked by
  workflow/rules/common.smk with snakemake.utils.validate(); the cross-references
  (dataset ids, variant names, scenes) are checked by sphablate.study.make_plan.
type: object
additionalProperties: false
required: [study, datasets_dir, resolution, fluence_points, variants, datasets, evolution, optics, depth_figures]
properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_-]*$"
    description: "study name; outputs go to results/<study>/ and reports/<study>/"
  datasets_dir:
    type: string
    description: "directory of the dataset cards (*.yaml) and points files, relative to the workflow directory"
  numba_cache_dir:
    type: string
    default: .numba_cache
    description: "SPHABLATE_CACHE_DIR shared by every run (numba kernels keyed by a digest of the sources) (relative to the workflow directory), so compilation is paid once"
  scene:
    type: object
    default: {}
    description: "scene overrides common to every run (any scene key, nested or dotted), e.g. {material: aluminium}"
  resolution:
    type: object
    description: "scene overrides that set the resolution of every run, e.g. {domain: {dimension: 3, size_um: [4.8, 4.8, 10.4], spacing_um: 0.2}}"
  fluence_points:
    type: integer
    minimum: 1
    description: "fluences per dataset, evenly spaced over the card's fluence range (ends included)"
  include_measured_fluences:
    type: boolean
    default: true
    description: "also simulate at every fluence that has a measured point (the metrics need them)"
  variants:
    type: object
    description: "variant name -> scene overrides; 'full' is the model as configured ({})"
    required: [full]
    additionalProperties:
      type: [object, "null"]
  datasets:
    type: object
    additionalProperties: false
    properties:
      select:
        description: "'all' (every card in datasets_dir) or a list of dataset ids"
        oneOf:
          - const: all
          - type: array
            items: {type: string}
            minItems: 1
      options:
        type: object
        description: "per-dataset settings, by dataset id"
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            variants:
              type: array
              items: {type: string}
              minItems: 1
              description: "variants run for this dataset (default [full])"
            fluence_points:
              type: integer
              minimum: 1
            scene:
              type: object
              description: "scene overrides for this dataset only (its runs get their own condition name)"
  evolution:
    type: object
    description: "the single run behind Figs 5-6 (temperature histories and particle snapshots)"
    additionalProperties: false
    required: [wavelength_nm, pulse_duration_ns, fluence_J_cm2, snapshot_times_ns, probe_depths_um]
    properties:
      wavelength_nm: {type: number}
      pulse_duration_ns: {type: number, exclusiveMinimum: 0}
      fluence_J_cm2: {type: number, exclusiveMinimum: 0}
      snapshot_times_ns: {type: array, items: {type: number, minimum: 0}, minItems: 1}
      probe_depths_um: {type: array, items: {type: number, minimum: 0}, minItems: 1}
      resolution:
        type: [object, "null"]
        default: null
        description: "scene overrides replacing the study resolution for this run (null - the study's)"
      scene:
        type: object
        default: {}
  optics:
    type: object
    additionalProperties: false
    required: [wavelengths_nm]
    properties:
      wavelengths_nm: {type: array, items: {type: number}, minItems: 1}
      material:
        type: [string, "null"]
        default: null
        description: "material tabulated in optics.nc (null - the study's scene material, default aluminium)"
  depth_figures:
    type: array
    description: "depth-vs-fluence figures (report figure name -> datasets drawn on it)"
    items:
      type: object
      additionalProperties: false
      required: [name, datasets]
      properties:
        name: {type: string, pattern: "^fig[0-9]{2}[A-Za-z0-9_-]*$"}
        datasets: {type: array, items: {type: string}, minItems: 1}
        title: {type: string}
  threads:
    type: object
    default: {1d: 1, 2d: 2, 3d: 2}
    description: "numba threads of one run, by domain dimension (Snakemake scales them down to --cores)"
    additionalProperties: false
    properties:
      1d: {type: integer, minimum: 1}
      2d: {type: integer, minimum: 1}
      3d: {type: integer, minimum: 1}
