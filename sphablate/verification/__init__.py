"""Reference solutions the SPH solver is verified against (tests/test_solver_verification.py,
tests/test_finite_volume.py, tests/test_prediction.py):

- :mod:`.duhamel` -- the analytic surface temperature of a constant-property half-space heated by the pulse;
- :mod:`.finite_volume` -- an independent finite-volume solve of the same 1D ablation problem (temperature-dependent
  properties, evaporation, phase explosion), the continuum reference of the prediction.
"""
