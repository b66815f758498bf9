"""The named bundles of arrays the numba kernels (:mod:`.step`, :mod:`.sweep`) take and update in place.

Each bundle is a namedtuple: numba passes it as a struct and reading a field costs
nothing, and a kernel names the field it reads, so two arrays of the same type
cannot be swapped silently the way positional arguments can. :class:`~.run.Run`
builds them once per run.

Indexing: particle ``i = (ix * ny + iy) * nz + iz`` (depth fastest, :mod:`.lattice`);
lattice column ``c = ix * ny + iy``; irradiated column ``a``, the a-th entry of
:attr:`Columns.number`. Masses and energies are per unit of the missing lateral
extent in 1D and 2D (m0 = rho0 dx^d), so "[J]" means J, J/m or J/m^2 in 3D, 2D, 1D,
"[W]" likewise, and "[m^d]" is a volume, an area or a length.

:class:`Clock` and :class:`Audit` hold 0-d arrays (read and written as ``clock.t[()]``):
mutable scalars that the kernels update in place and that cannot be indexed with
the slot of another bundle.

A parallel kernel binds each array it uses in a ``prange`` loop to a local name, one
assignment statement per array, before the loop (``P = padded.P``). numba 0.68 drops,
without an error, writes a ``prange`` body makes to an array it reaches through a
tuple (https://github.com/numba/numba/issues/7135): always when the loop writes
``padded.P[i]``, and in some kernels (not all) when the name was bound by tuple
unpacking (``T, k, V, cp = fields`` or ``a, b, c, d = x.a, x.b, x.c, x.d``, which
build a tuple). Reads through a tuple are correct, and so are writes in a kernel the
loop calls with the bundle.
"""

from collections import namedtuple

import numpy as np


def _bundle(name, doc, fields):
    """A namedtuple class with a docstring and one docstring (with units) per field."""
    cls = namedtuple(name, list(fields), module=__name__)
    cls.__doc__ = doc
    for field, text in fields.items():
        getattr(cls, field).__doc__ = text
    return cls


Particles = _bundle("Particles", "The state of every particle (arrays of N, the lattice's particles).", {
    "h": "specific enthalpy [J/kg], 0 at the ambient 300 K",
    "mfrac": "remaining mass over the initial mass m0 [1]",
    "state": "ACTIVE, BOUNDARY, EJECTED or EVAPORATED (:mod:`.lattice`) [int8]",
    "t_eject": "time the particle was ejected or evaporated [s]; NaN while in the target",
    "v_eject": "upward velocity of an ejected particle (Eq. 14) [m/s]",
})

Fields = _bundle("Fields", "Per-particle properties of the current step (arrays of N).", {
    "T": "temperature T(h) [K]",
    "k": "thermal conductivity [W/(m K)]; 0 for removed particles",
    "V": "SPH volume m / rho [m^d]; 0 for removed particles",
    "cp": "specific heat capacity [J/(kg K)]",
    "source": "surface energy source: the power [W] at the step's start while the step size is chosen, then the "
              "energy [J] of the step; non-zero only on the particles sharing a surface, zero between steps",
})

Stencil = _bundle("Stencil", "The fixed neighbour stencil (:attr:`.lattice.Lattice.stencil`) and lateral maps.", {
    "offsets": "(M, 3) lattice offsets (x, y, z) of the neighbours within 2h [lattice steps, int64]",
    "G": "(M,) conduction weight -W'(r)/r of each offset [1/m^(d+2)]",
    "r": "(M,) distance of each offset [m]",
    "xmap": "(nx + 2 reach,) simulated x index of (ix + offset + reach), -1 outside "
            "(:meth:`.lattice.Lattice.neighbour_map`) [int64]",
    "ymap": "(ny + 2 reach,) the same on y [int64]",
})

Columns = _bundle("Columns", "The surface of each irradiated column and its per-step work arrays.", {
    "number": "(n_cols,) lattice column number c of each irradiated column [int64]",
    "top": "(nx ny,) per lattice column c, the layer of its surface particle (the topmost still in the "
           "target; nz - boundary_layers once ablated down to the sinks) [int64]",
    "peak": "(n_cols,) highest temperature of the surface particle at the end of a step [K]",
    "R": "(n_cols,) reflectivity of the surface particle at the step's start [1]",
    "mdot": "(n_cols,) Hertz-Knudsen mass flux at the step's start (Eq. 15) [kg/(m^2 s)]",
    "loss": "(n_cols,) surface heat loss (Eq. 9) times the column area at the step's start [W]",
    "n_shares": "(n_cols,) number of particles taking the surface energy; 0 once ablated down to the sinks [int64]",
    "share_index": "(n_cols, max shares) those particles [int64]",
    "share": "(n_cols, max shares) their shares of the surface energy, summing to 1 [1]",
    "dm": "(n_cols,) mass evaporated from the surface particle in the step [kg]",
    "beam": "(n_cols,) the column's incident fluence over the peak fluence F(r)/F0 "
            "(:func:`sphablate.physics.beam.relative_fluence`) [1]",
    "transmission": "(n_cols,) transmission of the plume above the column at the step's start, exp(-tau) "
                    "(1 without physics.plume_shielding) [1]",
    "vapour_share": "(n_cols,) the vapour's part of the plume's optical depth, tau_v / tau [1]",
    "plume_atoms": "(n_cols,) evaporated atoms above the column per area [1/m^2]",
    "plume_energy": "(n_cols,) thermal and ionisation energy of that vapour per area [J/m^2]",
    "plume_thickness": "(n_cols,) thickness of the vapour slab [m]",
    "plume_temperature": "(n_cols,) temperature of the vapour [K] (0 while there is none)",
    "plume_droplets": "(n_cols,) mass ejected by phase explosion above the column per area [kg/m^2]",
    "plume_heat": "(n_cols,) laser energy the vapour absorbed in the step per area [J/m^2]",
    "front": "(n_cols,) 1 while the column's phase-explosion front runs (phase_explosion_front: held, "
             "held_conduction) [int64]",
})

ColumnPartials = _bundle(
    "ColumnPartials",
    "Per lattice column results of the parallel stages (arrays of nx ny), reduced serially in column order "
    "so that the result does not depend on the number of threads.", {
        "dt": "smallest step limit of the column's active particles [s]",
        "bad": "first particle of the column with a NaN/Inf rate, or -1 [int64]",
        "sink": "energy into the column's boundary particles in the step [J]",
        "heated": "number of top layers holding a particle warmer than COLD_ENTHALPY [int64]",
    })

Padded = _bundle("Padded", "The sweep's padded arrays (:mod:`.sweep`, length SweepPlan.size).", {
    "T": "temperature [K]",
    "k": "conductivity [W/(m K)]; 1 in empty ghosts and for removed particles",
    "Vk": "SPH volume times conductivity [m^(d-1) W/K]; 0 in empty ghosts and for removed particles",
    "P": "conduction power into the particle [W] (the complete sum after the sweep)",
    "C": "conductance sum sum_j c_ij [W/K] (the complete sum after a sweep that computes it)",
    "Q": "power terms where the particle is the second of a pair [W] (added into P by the sweep)",
    "D": "conductance terms where the particle is the second of a pair [W/K] (added into C)",
})

Clock = _bundle("Clock", "The progress of a run (0-d arrays).", {
    "t": "simulated time [s]",
    "steps": "steps taken [int64]",
    "bad": "the particle with a NaN/Inf rate when advance returned NON_FINITE [int64]",
    "heated": "number of top layers that have held a particle warmer than COLD_ENTHALPY [int64]",
    "conductance_steps": "steps on which the conductance sums were computed [int64]",
})

Audit = _bundle("Audit", "The energy audit accumulators since t = 0 (0-d arrays) [J].", {
    "incident": "laser energy incident on the irradiated columns [J]",
    "reflected": "laser energy reflected by the surface and leaving through the plume [J]",
    "plume": "laser energy the plume takes from the beam (physics.plume_shielding): absorbed by the vapour and "
             "the droplets, or scattered out of the beam by droplets of a radius [J]",
    "absorbed": "laser energy absorbed by the target, (1 - R) times what reaches the surface [J]",
    "loss": "surface heat loss (Eq. 9) [J]",
    "evaporation_latent": "latent heat L_v dm taken by evaporation [J]",
    "evaporation_sensible": "enthalpy dm h carried off by the evaporated mass [J]",
    "ejected": "enthalpy m h of the particles ejected by phase explosion [J]",
    "sink": "energy conducted into the boundary particles held at 300 K [J]",
})


def new_particles(initial_state):
    """Particles at 300 K (h = 0), whole, in the given initial states."""
    n = initial_state.size
    return Particles(h=np.zeros(n), mfrac=np.ones(n), state=initial_state.copy(), t_eject=np.full(n, np.nan),
                     v_eject=np.zeros(n))


def new_fields(n):
    """Zeroed Fields of n particles (filled by :func:`.step.update_properties`)."""
    return Fields(T=np.zeros(n), k=np.zeros(n), V=np.zeros(n), cp=np.zeros(n), source=np.zeros(n))


def new_columns(number, n_lattice_columns, ambient, max_shares=3, beam=None):
    """Columns of the irradiated lattice columns ``number``, surfaces at layer 0 and peaks at ``ambient`` [K];
    up to ``max_shares`` particles per column share its surface energy; ``beam`` their F(r)/F0 (default 1)."""
    n = number.size
    return Columns(number=number, top=np.zeros(n_lattice_columns, dtype=np.int64), peak=np.full(n, ambient),
                   R=np.zeros(n), mdot=np.zeros(n), loss=np.zeros(n), n_shares=np.zeros(n, dtype=np.int64),
                   share_index=np.zeros((n, max_shares), dtype=np.int64), share=np.zeros((n, max_shares)),
                   dm=np.zeros(n), beam=np.ones(n) if beam is None else np.asarray(beam, dtype=float),
                   transmission=np.ones(n), vapour_share=np.zeros(n), plume_atoms=np.zeros(n),
                   plume_energy=np.zeros(n), plume_thickness=np.zeros(n), plume_temperature=np.zeros(n),
                   plume_droplets=np.zeros(n), plume_heat=np.zeros(n), front=np.zeros(n, dtype=np.int64))


def new_partials(n_lattice_columns):
    """Zeroed ColumnPartials of the lattice's columns."""
    n = n_lattice_columns
    return ColumnPartials(dt=np.zeros(n), bad=np.zeros(n, dtype=np.int64), sink=np.zeros(n),
                          heated=np.zeros(n, dtype=np.int64))


def new_clock():
    """A Clock at t = 0 with every count zero."""
    return Clock(t=np.zeros(()), steps=np.zeros((), np.int64), bad=np.zeros((), np.int64),
                 heated=np.zeros((), np.int64), conductance_steps=np.zeros((), np.int64))


def new_audit():
    """An Audit with every accumulator zero."""
    return Audit(*(np.zeros(()) for _ in Audit._fields))
