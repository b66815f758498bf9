"""Physics of the Zhong et al. (2024) model, as numba-compiled scalar kernels.

Each module holds the formulas of one piece of physics. The kernels take a
:class:`sphablate.materials.KernelParams` tuple so that the numpy-facing
:class:`sphablate.materials.Material` methods and the numba solver evaluate the
very same code.
"""
