#!/usr/bin/env bash
# Run by Snakemake (--sdm conda) after creating the environment, from the workflow directory:
# install this repository's sphablate package into the environment (dependencies come from conda).
set -euo pipefail
python -m pip install --no-deps --no-build-isolation -e .
