"""The numba time loop: explicit SPH conduction, surface energy, evaporation, phase explosion.

One step from t to t + dt (Zhong et al. 2024, Secs 3.1-3.4):

1. T_i = T(h_i) from the enthalpy; k_i, rho_i and the SPH volume
   V_i = m_i / rho_i (or m_i / rho_0 with the lattice density).
2. Conduction (Eq. 8):  P_i = sum_j V_i V_j 4 k_i k_j / (k_i + k_j) G_ij (T_j - T_i),
   with G = -W'(r)/r, each pair computed once and added to both particles with
   opposite signs (:mod:`.sweep`), so conduction conserves the total enthalpy to
   round-off.
3. Surface of each irradiated column (its topmost active particle, temperature T_s):
   absorbed laser energy (1 - R(T_s)) Tr A int_t^{t+dt} I dt (Eqs 11-12, the exact
   pulse integral; R raised by roughness, Tr the plume's transmission, 1 without
   shielding), Hertz-Knudsen mass loss dm = mdot(T_s) A dt (Eq. 15, from the liquid
   only: below T_m the flux is < 1e-8 kg m-2 s-1) carrying its enthalpy and
   taking L_v dm from the column, and the Eq. 9 loss. The net energy enters the
   column's top spacing: with the voxel rule (paper Fig. 2) a particle of mass
   fraction f absorbs the fraction f and the one below it 1 - f (linear absorption
   over one spacing of material); with the divergence rule (Eq. 13) it is shared
   equally by the column's particles whose div r < 0.8 d (2.4 in 3D). With
   ``phase_explosion_front: held_conduction`` (``held``), T_s is 0.91 T_c in a column from an ejection
   on, for as long as the surface particle and the next one would still gain heat under a surface at
   0.91 T_c: the net flux (1 - R) I - L_v mdot - q_loss there times the area plus the two particles'
   conduction power (the last sweep's, negative while heat flows into the target) is positive (``held``:
   the net flux alone, conduction left out); then the particle's temperature again until the next
   ejection. The removal front's temperature, not the mean of the particle the last ejection exposed.
4. dt = min(max step, |dT| limit, diffusion limit m_i c_p,i / sum_j c_ij (the
   bound under which the explicit update keeps the maximum principle), mass-loss
   limit f_max m_0 / (mdot A), time left to the next output). The sums c_ij are
   computed only on steps where a bound on them says the diffusion limit could bind.
5. Update h_i = (m_i h_i + dt P_i + Q_i - dm h_i) / (m_i - dm); a surface particle
   at or above 0.91 T_c is ejected (flagged, flies off at the Eq. 14 velocity, no
   more heat exchange), one whose mass is gone is flagged evaporated, and the
   particle below becomes the surface. Boundary particles stay at 300 K; the
   energy they receive is the boundary sink of the energy audit.

:func:`advance` runs one step as a list of stages, each its own kernel taking the
named bundles of :mod:`.state`: :func:`working_depth` (the layers heated so far plus
the stencil reach), :func:`update_properties` (1), :func:`surface_rates` (3, at t),
:func:`step_bound` (4: maximum step, time left, mass-loss limit),
:func:`~.sweep.diffusion_may_limit` and :func:`~.sweep.conduction` (2),
:func:`step_limits` and :func:`smallest_step` (4: |dT| and diffusion limits),
:func:`deposit` (3, over [t, t + dt]), :func:`update_enthalpy` and
:func:`collect_columns` (5 and the boundary sink), :func:`evaporate` and
:func:`phase_explosion` (5: removal, the surface temperature peak), :func:`plume_update` (with
``physics.plume_shielding``: the removed material's transmission for the next step), :func:`tick`. Between the
pulses of a train, once the surface has solidified, a step is instead one implicit cool-down step
(:mod:`.dark`, ``numerics.dark_time_stepping: implicit``).
The parallel stages loop over lattice columns and leave per-column results in
:class:`~.state.ColumnPartials`, reduced serially in column order, so results do not
depend on the number of threads.
"""

import math
from collections import namedtuple

from numba import njit, prange

from ..physics.constants import BOLTZMANN
from ..physics.laser import time_to_next_pulse, train_fluence_between, train_intensity
from ..physics.losses import heat_loss_flux
from ..physics.optics import absorption_coefficient, reflectivity
from ..physics.plume import expand_plume, vapour_optical_depth
from ..physics.removal import ejection_velocity, evaporation_flux
from ..physics.roughness import rough_reflectivity
from ..physics.thermo import conductivity, density, heat_capacity, metal_conductivity, temperature
from .dark import dark_step, relaxed
from .lattice import ACTIVE, BOUNDARY, EJECTED, EVAPORATED
from .sweep import conduction, copy_mirror_ghosts, diffusion_may_limit

#: The fields of :class:`StepConfig` by what they describe (SI units). The kernels take one flat tuple: numba's
#: parallel regions refuse a tuple of tuples ("scalar type ... given for non scalar argument") and a tuple built in
#: their body, so the bundles are these groups, filled in one place (:func:`step_config`).
STEP_CONFIG_GROUPS = {
    # particles per axis, dimension, sink layers, spacing dx [m], the particle's measure dx^d [m^d] and its column's
    # area [m^(d-1)], the surface-detection threshold of Eq. 13, the 300 K density [kg/m3], the particle mass [kg]
    "geometry": ("nx", "ny", "nz", "dimension", "boundary_layers", "spacing", "measure", "area",
                 "divergence_threshold", "rho0", "m0"),
    # wavelength [m], solid reflectivity [1], peak fluence F0 [J/m2], the Eq. 12 window tau [s], pulses N and their
    # period 1/f [s], the droplets' mass absorption [m2/kg] (plume shielding; 0 without), the share of the light the
    # roughness reflects twice [1]
    "laser": ("wavelength", "solid_reflectivity", "fluence", "duration", "pulses", "period", "droplet_absorption",
              "double_reflection_fraction"),
    # the physics and numerics switches, and serial: plain loops instead of parallel regions (one thread)
    "switches": ("fresnel", "evaporation", "phase_explosion", "heat_loss", "lattice_density", "voxel",
                 "interval_pairs", "beer_lambert", "mirror_surface", "extrapolated_surface", "plume_shielding",
                 "held_front", "front_conduction", "implicit_dark", "serial"),
    # the largest step [s] in a pulse and between pulses, temperature change [K] and mass fraction [1] per step
    "limits": ("max_dt", "max_dT", "max_mass_fraction", "max_dt_dark"),
}
#: Everything the kernels read of one run (:data:`STEP_CONFIG_GROUPS`), built by :func:`step_config`.
StepConfig = namedtuple("StepConfig", [name for group in STEP_CONFIG_GROUPS.values() for name in group])


def step_config(scene, lattice, droplet_absorption, serial=True):
    """The :class:`StepConfig` of a scene (resolved: :meth:`sphablate.scene.Scene.resolved`) on its lattice
    (:class:`~.lattice.Lattice`), with the droplets' mass absorption [m2/kg] (0 without plume shielding); the
    material and the solid reflectivity are the scene's."""
    las, phy, num = scene.laser, scene.physics, scene.numerics
    rho0 = float(scene.material().density(300.0))
    nx, ny, nz = lattice.shape
    geometry = dict(nx=nx, ny=ny, nz=nz, dimension=lattice.dimension, boundary_layers=lattice.boundary_layers,
                    spacing=lattice.spacing, measure=lattice.particle_measure, area=lattice.column_area,
                    divergence_threshold=0.8 * lattice.dimension, rho0=rho0, m0=rho0 * lattice.particle_measure)
    laser = dict(wavelength=las.wavelength_nm * 1e-9, solid_reflectivity=scene.solid_reflectivity(),
                 fluence=scene.peak_fluence_J_m2, duration=scene.pulse_window_s, pulses=las.pulses,
                 period=scene.pulse_period_s, droplet_absorption=droplet_absorption,
                 double_reflection_fraction=scene.double_reflection_fraction)
    switches = dict(
        fresnel=phy.fresnel_reflectivity, evaporation=phy.evaporation, phase_explosion=phy.phase_explosion,
        heat_loss=phy.heat_loss, lattice_density=phy.density_in_conduction == "lattice",
        voxel=num.surface_detection == "voxel",
        interval_pairs=phy.dielectric_transition and phy.dielectric_transition_pairs == "interval",
        beer_lambert=num.laser_absorption == "beer_lambert", mirror_surface=num.free_surface == "mirror",
        extrapolated_surface=num.surface_temperature == "extrapolated", plume_shielding=phy.plume_shielding,
        held_front=num.phase_explosion_front in ("held", "held_conduction"),
        front_conduction=num.phase_explosion_front == "held_conduction",
        implicit_dark=num.dark_time_stepping == "implicit",
        serial=serial)
    limits = dict(max_dt=num.max_time_step_s, max_dT=num.max_temperature_change_K,
                  max_mass_fraction=num.max_mass_loss_fraction,
                  max_dt_dark=num.max_time_step_between_pulses_s or math.inf)
    return StepConfig(**geometry, **laser, **switches, **limits)

#: enthalpy [J/kg] below which a particle counts as untouched (~1e-9 K): layers
#: deeper than the last one holding a warmer particle, plus the stencil reach, are not swept
COLD_ENTHALPY = 1e-6

# error codes returned by advance()
OK, NON_FINITE = 0, 1


@njit(cache=True)
def initial_heated_depth(cfg, particles, clock):
    """Raise clock.heated to the number of top layers holding an active particle warmer than
    COLD_ENTHALPY in the state as handed in (which may have been set from outside)."""
    nz = cfg.nz
    h, state = particles.h, particles.state
    for i in range(h.size):
        if state[i] == ACTIVE and h[i] > COLD_ENTHALPY and i % nz + 1 > clock.heated[()]:
            clock.heated[()] = i % nz + 1


@njit(cache=True, inline="always")
def working_depth(cfg, sp, columns, clock):
    """Layers the step works on: the heated depth (at least each irradiated column's surface and the
    layer below, which take energy) plus the stencil reach, at most nz."""
    heated = clock.heated[()]
    for a in range(columns.number.size):
        heated = max(heated, columns.top[columns.number[a]] + 2)
    return min(cfg.nz, heated + sp.reach)


@njit(cache=True, inline="always")
def _properties_of_column(col, cfg, p, depth, h, mfrac, state, T, k, V, cp, Tp, kp, Vkp, index):
    """:func:`update_properties` of lattice column ``col``. Inlined into a ``prange`` body, it takes the arrays it
    writes as arguments, each bound to a name before the loop (writes through a bundle there are lost, see
    :mod:`.state`)."""
    nz = cfg.nz
    for i in range(col * nz, col * nz + depth):
        T[i] = temperature(h[i], p)
        cp[i] = heat_capacity(T[i], p)
        q = index[i]
        Tp[q] = T[i]
        if state[i] >= EJECTED:
            k[i] = 0.0
            V[i] = 0.0
            kp[q] = 1.0
            Vkp[q] = 0.0
            continue
        k[i] = conductivity(T[i], p)
        rho = cfg.rho0 if cfg.lattice_density else density(T[i], p)
        V[i] = mfrac[i] * cfg.measure * cfg.rho0 / rho
        # the sweep's pairs: with interval pairs the metal's k (dielectric_pairs adds the rest)
        kp[q] = metal_conductivity(T[i], p) if cfg.interval_pairs else k[i]
        Vkp[q] = V[i] * kp[q]


@njit(parallel=True, cache=True)
def update_properties(cfg, p, depth, particles, fields, sp, padded):
    """Fill T [K], k [W/(m K)], V (SPH volume [m^d]) and c_p [J/(kg K)] of the particles in
    the top ``depth`` layers from their enthalpy.

    Also loads the padded arrays of the sweep (:mod:`.sweep`): T, k and V k, with
    V k = 0 and k = 1 for removed particles (no exchange), and the mirror ghosts. On one thread the
    columns are a plain loop (a parallel region costs microseconds even then, a 1D column's whole step).
    """
    # one statement per array, before the prange: writes through a tuple are lost (see .state)
    h = particles.h
    mfrac = particles.mfrac
    state = particles.state
    T = fields.T
    k = fields.k
    V = fields.V
    cp = fields.cp
    Tp = padded.T
    kp = padded.k
    Vkp = padded.Vk
    index = sp.index
    if cfg.serial:
        for col in range(cfg.nx * cfg.ny):
            _properties_of_column(col, cfg, p, depth, h, mfrac, state, T, k, V, cp, Tp, kp, Vkp, index)
    else:
        for col in prange(cfg.nx * cfg.ny):
            _properties_of_column(col, cfg, p, depth, h, mfrac, state, T, k, V, cp, Tp, kp, Vkp, index)
    copy_mirror_ghosts(sp, depth, padded, cfg.serial)


@njit(cache=True, inline="always")
def position_divergence(i, cfg, stencil, state, V):
    """div r_i = sum_j V_j r_ij^2 G_ij over present neighbours (Eq. 13) [1]; d on a full lattice."""
    offsets, G, r, xmap, ymap = stencil.offsets, stencil.G, stencil.r, stencil.xmap, stencil.ymap
    nx, ny, nz = cfg.nx, cfg.ny, cfg.nz
    pad = (xmap.size - nx) // 2
    iz = i % nz
    col = i // nz
    iy = col % ny
    ix = col // ny
    div = 0.0
    for o in range(G.size):
        jx = xmap[ix + offsets[o, 0] + pad]
        jy = ymap[iy + offsets[o, 1] + pad]
        jz = iz + offsets[o, 2]
        if jx < 0 or jy < 0 or jz < 0 or jz >= nz:
            continue
        j = (jx * ny + jy) * nz + jz
        if state[j] < EJECTED:
            div += V[j] * r[o] * r[o] * G[o]
    return div


@njit(cache=True, inline="always")
def beer_lambert_shares(first, stop, cfg, p, mfrac, T, idx, share):
    """Shares [1] of the absorbed energy of the particles first, first + 1, ... (< stop) of a column:
    Eq. 10 integrated over each particle's depth, exp(-A_k) - exp(-A_k+1) with the optical depth
    A_k = sum over the particles above of alpha(T) x their thickness (mass fraction x dx; Eq. 20).

    Stops when the light left is below 1e-12 or idx is full; what is left goes to the last
    particle, so the shares sum to 1. Writes idx and share; returns their count.
    """
    n = 0
    left = 1.0
    i = first
    while i < stop and n < idx.size:
        depth = absorption_coefficient(T[i], cfg.wavelength, p) * mfrac[i] * cfg.spacing
        below = left * math.exp(-depth)
        idx[n] = i
        share[n] = left - below
        left = below
        n += 1
        i += 1
        if left < 1e-12:
            break
    share[n - 1] += left
    return n


@njit(cache=True, inline="always")
def surface_shares(c, top, cfg, p, stencil, particles, fields, idx, share):
    """Particles of lattice column c (surface at layer ``top``) that take its surface energy, and their
    shares [1] (summing to 1).

    Writes up to idx.size particle indices into idx and shares into share; returns their count.
    """
    state, mfrac = particles.state, particles.mfrac
    nz = cfg.nz
    base = c * nz
    last = nz - cfg.boundary_layers  # first bottom-boundary layer
    if cfg.beer_lambert:
        return beer_lambert_shares(base + top, base + last, cfg, p, mfrac, fields.T, idx, share)
    if cfg.voxel:
        i = base + top
        f = min(mfrac[i], 1.0)
        idx[0] = i
        share[0] = f
        if f < 1.0 and top + 1 < last:
            idx[1] = i + 1
            share[1] = 1.0 - f
            return 2
        share[0] = 1.0
        return 1
    n = 0
    for iz in range(top, min(top + 3, last)):
        i = base + iz
        if position_divergence(i, cfg, stencil, state, fields.V) < cfg.divergence_threshold:
            idx[n] = i
            n += 1
    if n == 0:
        idx[0] = base + top
        n = 1
    for a in range(n):
        share[a] = 1.0 / n
    return n


@njit(cache=True, inline="always")
def surface_temperature(i, has_below, cfg, p, mfrac, state, T):
    """The surface temperature [K] of a column whose surface particle is i.

    ``surface_temperature: particle``: T_i, the particle's mean over its spacing. ``extrapolated``:
    T at i's top face, linear through the centres of i (thickness f dx) and the particle below,
    T_i + (T_i - T_below) f / (f + 1), at most T_c (T_i when there is no active particle below).
    """
    if not cfg.extrapolated_surface or not has_below or state[i + 1] != ACTIVE:
        return T[i]
    return face_temperature(T[i], T[i + 1], mfrac[i], p)


@njit(cache=True, inline="always")
def face_temperature(T_top, T_below, f, p):
    """T [K] at the top face of a surface particle of mass fraction f: linear through its centre (T_top)
    and the centre of the particle below (T_below), T_top + (T_top - T_below) f / (f + 1), at most T_c."""
    return min(T_top + (T_top - T_below) * f / (f + 1.0), p.critical_temperature)


@njit(cache=True, inline="always")
def net_surface_flux(Ts, incident, cfg, p):
    """Net flux [W/m2] into a surface at T_s [K] under the incident intensity [W/m2] that reaches it:
    (1 - R(T_s)) incident - L_v mdot(T_s) - q_loss(T_s), each term as the step takes it."""
    q = (1.0 - surface_reflectivity(Ts, cfg, p)) * incident
    if cfg.evaporation and Ts >= p.melting_point:
        q -= p.latent_heat_vaporisation * evaporation_flux(Ts, p)
    if cfg.heat_loss:
        q -= heat_loss_flux(Ts, p)
    return q


@njit(cache=True, inline="always")
def surface_reflectivity(Ts, cfg, p):
    """Reflectivity [1] of the surface at T_s [K]: R(T_s) of the smooth surface (:func:`~sphablate.physics.optics.
    reflectivity`), raised by the reflections between the asperities of a rough one
    (:func:`~sphablate.physics.roughness.rough_reflectivity`; none on a smooth surface)."""
    return rough_reflectivity(reflectivity(Ts, cfg.wavelength, cfg.solid_reflectivity, cfg.fresnel, p),
                              cfg.double_reflection_fraction)


@njit(cache=True, inline="always")
def _surface_of_column(a, I_t, cfg, p, particles, fields, stencil, columns, n_shares, R_col, mdot_col, loss_col,
                       front, source, P, index):
    """:func:`surface_rates` of irradiated column ``a``. Inlined into both loops (as a call it passes every array of
    its bundles as a separate argument, which cost a 3D box twice the stage's time once StepConfig grew), so it
    writes only the arrays it takes, each bound to a name before the loop (writes through a bundle in a ``prange``
    body are lost, see :mod:`.state`)."""
    T = fields.T
    top = columns.top
    nz = cfg.nz
    last = nz - cfg.boundary_layers
    c = columns.number[a]
    n_shares[a] = 0
    if top[c] >= last:
        return
    i = c * nz + top[c]
    incident = columns.transmission[a] * I_t * columns.beam[a]
    Ts = surface_temperature(i, top[c] + 1 < last, cfg, p, particles.mfrac, particles.state, T)
    if cfg.held_front and front[a]:
        T_pe = p.phase_explosion_fraction * p.critical_temperature
        gain = net_surface_flux(T_pe, incident, cfg, p) * cfg.area
        if cfg.front_conduction:  # the surface particle and the next one to be exposed
            gain += P[index[i]]
            if top[c] + 1 < last and particles.state[i + 1] == ACTIVE:
                gain += P[index[i + 1]]
        if gain > 0.0:
            Ts = T_pe
        else:
            front[a] = 0  # the surface can no longer be held at 0.91 T_c: the front stops
    R = surface_reflectivity(Ts, cfg, p)
    mdot = evaporation_flux(Ts, p) if (cfg.evaporation and Ts >= p.melting_point) else 0.0
    loss = heat_loss_flux(Ts, p) * cfg.area if cfg.heat_loss else 0.0
    R_col[a] = R
    mdot_col[a] = mdot
    loss_col[a] = loss
    n = surface_shares(c, top[c], cfg, p, stencil, particles, fields, columns.share_index[a], columns.share[a])
    n_shares[a] = n
    q = (1.0 - R) * incident * cfg.area - p.latent_heat_vaporisation * mdot * cfg.area - loss
    for b in range(n):
        source[columns.share_index[a, b]] += columns.share[a, b] * q


@njit(parallel=True, cache=True)
def surface_rates(t, cfg, p, particles, fields, stencil, columns, sp, padded):
    """Per irradiated column at time t [s], the reflectivity, evaporation flux, heat loss and
    the particles sharing the surface energy (columns.R, mdot, loss, n_shares, share_index, share), and
    the surface power [W] at t added to fields.source (for the step size). ``held_conduction`` reads the surface
    particle's conduction power from the last sweep (padded.P at sp.index)."""
    I_t = train_intensity(t, cfg.fluence, cfg.duration, cfg.pulses, cfg.period)
    # one statement per array, before the prange: writes through a tuple are lost (see .state)
    n_shares = columns.n_shares
    R_col = columns.R
    mdot_col = columns.mdot
    loss_col = columns.loss
    front = columns.front
    source = fields.source
    P = padded.P
    index = sp.index
    if cfg.serial:
        for a in range(columns.number.size):
            _surface_of_column(a, I_t, cfg, p, particles, fields, stencil, columns, n_shares, R_col, mdot_col,
                               loss_col, front, source, P, index)
    else:
        for a in prange(columns.number.size):
            _surface_of_column(a, I_t, cfg, p, particles, fields, stencil, columns, n_shares, R_col, mdot_col,
                               loss_col, front, source, P, index)


@njit(cache=True, inline="always")
def step_bound(t, t_cap, cfg, columns):
    """The step [s] as far as known before the sweep: the maximum step (between the pulses of a train and after
    the last, ``max_dt_dark``, not crossing the next pulse's start), the time left to t_cap (the next time the
    state is needed exactly) and each column's mass-loss limit f_max m0 / (mdot A)."""
    cap = cfg.max_dt
    if cfg.max_dt_dark != cfg.max_dt:
        dark = time_to_next_pulse(t, cfg.duration, cfg.pulses, cfg.period)
        if dark > 0.0:
            cap = min(cfg.max_dt_dark, dark)
    dt = min(cap, t_cap - t)
    for a in range(columns.number.size):
        if columns.mdot[a] > 0.0:
            dt = min(dt, cfg.max_mass_fraction * cfg.m0 / (columns.mdot[a] * cfg.area))
    return dt


@njit(cache=True, inline="always")
def mirror_surface_pairs(with_conductance, cfg, sp, stencil, columns, padded):
    """The missing kernel support at the free surface, as mirror images (``free_surface: mirror``).

    A particle i within the stencil reach below its column's surface misses the neighbours the
    stencil puts above a surface (removed particles, or above the box). Each such neighbour, at
    offset o and layer L above the surface of its column c' (top layer t'), is taken as the mirror
    image of particle j of c' at layer 2 t' - L - 1: a pair of conductance c = 4 G(o) V_i k_i V_j
    k_j / (k_i + k_j) [W/K], added as half a pair term to i and j with opposite signs. On a flat
    surface the image pairs come in couples (i sees j's image where j sees i's), so i receives
    c (T_j - T_i) as from a ghost particle holding j's values, and the total enthalpy is conserved
    exactly on any surface. Power [W] into padded.P (and conductance into padded.C when asked).
    """
    # one statement per array (see .state); a serial kernel, so the sums do not depend on threads
    Tp = padded.T
    kp = padded.k
    Vkp = padded.Vk
    P = padded.P
    C = padded.C
    index = sp.index
    offsets = stencil.offsets
    G = stencil.G
    xmap = stencil.xmap
    ymap = stencil.ymap
    top = columns.top
    nx, ny, nz = cfg.nx, cfg.ny, cfg.nz
    last = nz - cfg.boundary_layers
    pad = (xmap.size - nx) // 2
    for ix in range(nx):
        for iy in range(ny):
            c = ix * ny + iy
            t = top[c]
            if t >= last:
                continue
            for a in range(t, min(t + sp.reach, nz)):
                qi = index[c * nz + a]
                if Vkp[qi] == 0.0:
                    continue
                for o in range(G.size):
                    L = a + offsets[o, 2]
                    jx = xmap[ix + offsets[o, 0] + pad]
                    jy = ymap[iy + offsets[o, 1] + pad]
                    if jx < 0 or jy < 0:
                        continue
                    cj = jx * ny + jy
                    tj = top[cj]
                    if L >= tj or tj >= last:
                        continue  # a neighbour in the target, or a column ablated down to the sinks
                    b = 2 * tj - L - 1
                    if b >= nz:
                        continue
                    qj = index[cj * nz + b]
                    if qj == qi or Vkp[qj] == 0.0:
                        continue
                    half = 2.0 * G[o] * Vkp[qi] * Vkp[qj] / (kp[qi] + kp[qj])
                    f = half * (Tp[qj] - Tp[qi])
                    P[qi] += f
                    P[qj] -= f
                    if with_conductance:
                        C[qi] += half
                        C[qj] += half


@njit(cache=True, inline="always")
def dielectric_pairs(with_conductance, cfg, p, depth, sp, padded):
    """The dielectric-transition conductivity of each pair by its temperature interval
    (``dielectric_transition_pairs: interval``).

    The sweep gave every pair the metal's harmonic mean k_m = 2 k_i k_j / (k_i + k_j) (no switch).
    A pair whose interval [T_lo, T_hi] reaches above the onset T_d = 0.8 T_c takes, instead,
    (1 - phi) k_m + phi k_d with phi the part of the interval above T_d (1 for T_lo >= T_d) and
    k_d = 2000 W/(m K): here the pair term 2 G V_i V_j phi (k_d - k_m) (T_j - T_i) is added, with
    opposite signs, to both. A pair entirely above T_d gets k_d as in the paper; a pair straddling
    it, what the continuum with a jump of k at T_d gives between the two particles, so the
    result converges with dx. Power [W] into padded.P (conductance into padded.C when asked).
    """
    Tp = padded.T
    kp = padded.k
    Vkp = padded.Vk
    P = padded.P
    C = padded.C
    onset = p.dielectric_fraction * p.critical_temperature
    k_d = p.dielectric_conductivity
    L = sp.layer
    hot = -1  # deepest layer with a particle above the onset
    for la in range(depth):
        for q in range(la * L, la * L + sp.span):
            if Tp[q] >= onset and Vkp[q] > 0.0:
                hot = la
    for la in range(hot + 1):
        for q in range(la * L, la * L + sp.span):
            if Vkp[q] == 0.0:
                continue
            for o in range(sp.shifts.size):
                r = q + sp.shifts[o]
                if Vkp[r] == 0.0:
                    continue
                lo = min(Tp[q], Tp[r])
                hi = max(Tp[q], Tp[r])
                if hi < onset:
                    continue
                phi = 1.0 if lo >= onset else (hi - onset) / (hi - lo)
                k_m = 2.0 * kp[q] * kp[r] / (kp[q] + kp[r])
                # sweep weights are 4 G: 2 G V_i V_j = weight / 2 (Vk / k) (Vk / k)
                extra = 0.5 * sp.weights[o] * (Vkp[q] / kp[q]) * (Vkp[r] / kp[r]) * phi * (k_d - k_m)
                f = extra * (Tp[r] - Tp[q])
                P[q] += f
                P[r] -= f
                if with_conductance:
                    C[q] += extra
                    C[r] += extra


@njit(cache=True, inline="always")
def _limits_of_column(col, dt, with_conductance, cfg, depth, state, mfrac, cp, source, P, C, index, col_dt, col_bad):
    """:func:`step_limits` of lattice column ``col`` (the arrays as for :func:`_properties_of_column`)."""
    nz = cfg.nz
    limit = dt
    col_bad[col] = -1
    for i in range(col * nz, col * nz + depth):
        if state[i] != ACTIVE:
            continue
        rate = P[index[i]] + source[i]
        if not math.isfinite(rate):
            col_bad[col] = i
            break
        heat_cap = mfrac[i] * cfg.m0 * cp[i]
        if rate != 0.0:
            limit = min(limit, cfg.max_dT * heat_cap / abs(rate))
        if with_conductance and C[index[i]] > 0.0:
            limit = min(limit, heat_cap / C[index[i]])
    col_dt[col] = limit


@njit(parallel=True, cache=True)
def step_limits(dt, with_conductance, cfg, depth, particles, fields, sp, padded, partials):
    """Per lattice column, the smallest of dt [s], the |dT| limits and (if computed) the
    diffusion limits of its active particles in the top ``depth`` layers, into partials.dt;
    partials.bad = a particle with a NaN/Inf rate, or -1."""
    # one statement per array, before the prange: writes through a tuple are lost (see .state)
    state = particles.state
    mfrac = particles.mfrac
    cp = fields.cp
    source = fields.source
    P = padded.P
    C = padded.C
    col_dt = partials.dt
    col_bad = partials.bad
    index = sp.index
    if cfg.serial:
        for col in range(cfg.nx * cfg.ny):
            _limits_of_column(col, dt, with_conductance, cfg, depth, state, mfrac, cp, source, P, C, index, col_dt,
                              col_bad)
    else:
        for col in prange(cfg.nx * cfg.ny):
            _limits_of_column(col, dt, with_conductance, cfg, depth, state, mfrac, cp, source, P, C, index, col_dt,
                              col_bad)


@njit(cache=True, inline="always")
def smallest_step(dt, partials):
    """The partials of :func:`step_limits` reduced in column order: (the step [s], -1), or (dt, the
    first particle with a NaN/Inf rate, as a serial scan would find it)."""
    for col in range(partials.dt.size):
        if partials.bad[col] >= 0:
            return dt, partials.bad[col]
        dt = min(dt, partials.dt[col])
    return dt, -1


@njit(cache=True, inline="always")
def deposit(t, dt, cfg, p, particles, fields, columns, audit):
    """The surface energy [J] of [t, t + dt] (exact pulse integral) into fields.source, in
    place of the power at t; the evaporated mass [kg] into columns.dm; incident, reflected, plume, absorbed,
    loss and latent heat into the audit.

    Through a plume of transmission Tr the surface receives Tr E of the incident E and absorbs (1 - R) Tr E;
    the reflected R Tr E crosses the plume again, so R Tr^2 E leaves and the plume absorbs
    (1 - Tr) E + R Tr (1 - Tr) E, the vapour its share tau_v / tau of it (columns.plume_heat [J/m^2]).
    """
    mfrac, source = particles.mfrac, fields.source
    number, top = columns.number, columns.top
    col_n, col_idx, col_share = columns.n_shares, columns.share_index, columns.share
    nz = cfg.nz
    for a in range(number.size):
        for b in range(col_n[a]):
            source[col_idx[a, b]] = 0.0
    incident_peak = train_fluence_between(t, t + dt, cfg.fluence, cfg.duration, cfg.pulses, cfg.period) * cfg.area
    for a in range(number.size):
        if col_n[a] == 0:
            continue
        c = number[a]
        i = c * nz + top[c]
        incident = incident_peak * columns.beam[a]
        Tr = columns.transmission[a]
        through = Tr * incident
        absorbed = (1.0 - columns.R[a]) * through
        reflected = columns.R[a] * through
        plume = incident - through + reflected * (1.0 - Tr)
        audit.reflected[()] += reflected * Tr
        audit.plume[()] += plume
        columns.plume_heat[a] = columns.vapour_share[a] * plume / cfg.area
        dm = min(columns.mdot[a] * cfg.area * dt, mfrac[i] * cfg.m0)
        latent = p.latent_heat_vaporisation * dm
        loss = columns.loss[a] * dt
        audit.incident[()] += incident
        audit.absorbed[()] += absorbed
        audit.loss[()] += loss
        audit.evaporation_latent[()] += latent
        columns.dm[a] = dm
        q = absorbed - latent - loss
        for b in range(col_n[a]):
            source[col_idx[a, b]] += col_share[a, b] * q


@njit(cache=True, inline="always")
def _enthalpy_of_column(col, dt, cfg, depth, sunk, h, mfrac, state, source, P, index, col_sink, col_heated):
    """:func:`update_enthalpy` of lattice column ``col`` (the arrays as for :func:`_properties_of_column`)."""
    nz = cfg.nz
    sink = 0.0
    heated = 0
    for iz in range(sunk):
        i = col * nz + iz
        if state[i] == BOUNDARY:
            sink += dt * P[index[i]]
        elif state[i] == ACTIVE and iz < depth:
            h[i] = h[i] + (dt * P[index[i]] + source[i]) / (mfrac[i] * cfg.m0)
            source[i] = 0.0
            if h[i] > COLD_ENTHALPY:
                heated = iz + 1
    col_sink[col] = sink
    col_heated[col] = heated


@njit(parallel=True, cache=True)
def update_enthalpy(dt, cfg, depth, sunk, particles, fields, sp, padded, partials):
    """h_i += (dt P_i + Q_i) / m_i [J/kg] for the active particles of the top ``depth``
    layers (Q_i = fields.source, the surface energy, then cleared); per column, the energy [J] into its boundary
    particles of the top ``sunk`` layers (partials.sink) and the number of top layers holding a particle warmer
    than COLD_ENTHALPY (partials.heated)."""
    # one statement per array, before the prange: writes through a tuple are lost (see .state)
    h = particles.h
    mfrac = particles.mfrac
    state = particles.state
    source = fields.source
    P = padded.P
    col_sink = partials.sink
    col_heated = partials.heated
    index = sp.index
    if cfg.serial:
        for col in range(cfg.nx * cfg.ny):
            _enthalpy_of_column(col, dt, cfg, depth, sunk, h, mfrac, state, source, P, index, col_sink, col_heated)
    else:
        for col in prange(cfg.nx * cfg.ny):
            _enthalpy_of_column(col, dt, cfg, depth, sunk, h, mfrac, state, source, P, index, col_sink, col_heated)


@njit(cache=True, inline="always")
def collect_columns(partials, clock, audit):
    """Reduced in column order: the boundary sink [J] into the audit, the heated depth into
    the clock."""
    for col in range(partials.sink.size):
        audit.sink[()] += partials.sink[col]
        clock.heated[()] = max(clock.heated[()], partials.heated[col])


@njit(cache=True, inline="always")
def evaporate(t_end, cfg, p, particles, columns, audit):
    """The evaporated mass columns.dm leaves each surface particle with its enthalpy
    (audit.evaporation_sensible [J]); one left with no mass is flagged EVAPORATED at t_end [s] and
    the particle below becomes the surface. With plume shielding the mass joins the column's vapour,
    with (3/2) k T_v per atom at the Knudsen-layer temperature T_v (:mod:`sphablate.physics.plume`)."""
    h, mfrac, state, t_eject = particles.h, particles.mfrac, particles.state, particles.t_eject
    number, top = columns.number, columns.top
    nz = cfg.nz
    for a in range(number.size):
        if columns.n_shares[a] == 0:
            continue
        c = number[a]
        i = c * nz + top[c]
        dm = columns.dm[a]
        if dm > 0.0:
            m = mfrac[i] * cfg.m0
            audit.evaporation_sensible[()] += dm * h[i]
            if cfg.plume_shielding:
                atoms = dm / (p.atomic_mass * cfg.area)
                columns.plume_atoms[a] += atoms
                columns.plume_energy[a] += atoms * 1.5 * BOLTZMANN * p.knudsen_temperature_ratio * temperature(h[i], p)
            mfrac[i] = (m - dm) / cfg.m0
            if mfrac[i] <= 1e-12:
                audit.evaporation_sensible[()] += mfrac[i] * cfg.m0 * h[i]
                mfrac[i] = 0.0
                state[i] = EVAPORATED
                t_eject[i] = t_end
                top[c] += 1


@njit(cache=True, inline="always")
def phase_explosion(t_end, cfg, p, particles, columns, audit):
    """Each column's surface temperature [K] (as ``numerics.surface_temperature`` takes it) into
    columns.peak, then phase explosion: surface
    particles at or above 0.91 T_c are flagged EJECTED at t_end [s] with the Eq. 14 velocity, their
    enthalpy [J] into audit.ejected, and the particle below becomes the surface; with
    ``phase_explosion_front: held`` or ``held_conduction`` the column's front starts (columns.front = 1)."""
    h, mfrac, state = particles.h, particles.mfrac, particles.state
    number, top, peak = columns.number, columns.top, columns.peak
    nz = cfg.nz
    last = nz - cfg.boundary_layers
    T_pe = p.phase_explosion_fraction * p.critical_temperature
    for a in range(number.size):
        c = number[a]
        while top[c] < last:
            i = c * nz + top[c]
            Ti = temperature(h[i], p)
            Ts = Ti
            if cfg.extrapolated_surface and top[c] + 1 < last and state[i + 1] == ACTIVE:
                Ts = face_temperature(Ti, temperature(h[i + 1], p), mfrac[i], p)
            peak[a] = max(peak[a], Ts)
            if not cfg.phase_explosion or Ti < T_pe:
                break
            audit.ejected[()] += mfrac[i] * cfg.m0 * h[i]
            columns.plume_droplets[a] += mfrac[i] * cfg.m0 / cfg.area
            state[i] = EJECTED
            particles.t_eject[i] = t_end
            particles.v_eject[i] = ejection_velocity(Ti, p)
            top[c] += 1
            if cfg.held_front:
                columns.front[a] = 1


@njit(cache=True, inline="always")
def plume_update(dt, cfg, p, columns):
    """Each column's plume after the step dt [s]: the laser energy its vapour absorbed (columns.plume_heat)
    added, the slab expanded and cooled (:func:`~sphablate.physics.plume.expand_plume`), and its
    transmission exp(-(tau_v + tau_d)) and vapour share for the next step: tau_v of the Saha-ionised vapour
    (:func:`~sphablate.physics.plume.vapour_optical_depth`), tau_d = kappa_d sigma_d of the droplets."""
    for a in range(columns.number.size):
        energy, thickness, T = expand_plume(columns.plume_atoms[a], columns.plume_energy[a] + columns.plume_heat[a],
                                            columns.plume_thickness[a], dt, p)
        columns.plume_energy[a] = energy
        columns.plume_thickness[a] = thickness
        columns.plume_temperature[a] = T
        columns.plume_heat[a] = 0.0
        tau_v = vapour_optical_depth(columns.plume_atoms[a], thickness, T, cfg.wavelength, p)
        tau = tau_v + cfg.droplet_absorption * columns.plume_droplets[a]
        columns.transmission[a] = math.exp(-tau)
        columns.vapour_share[a] = tau_v / tau if tau > 0.0 else 0.0


@njit(cache=True, inline="always")
def tick(clock, t_end):
    """The clock to the end of the step, t_end [s], one more step."""
    clock.t[()] = t_end
    clock.steps[()] += 1


@njit(cache=True)
def advance(t_stop, t_cap, max_steps, cfg, p, sp, particles, fields, stencil, columns, padded, partials, clock,
            audit):
    """Advance the state from clock.t to t_stop [s] (at most max_steps steps); bundles updated in place.

    No step crosses t_cap >= t_stop [s]: with t_cap = t_stop the run ends exactly at t_stop (a
    snapshot, the end); with a later t_cap it stops at the end of the first step at or after t_stop,
    so that recording a history there does not shorten a step.

    ``p`` are the material's kernel parameters, ``sp`` the :class:`.sweep.SweepPlan`, the
    bundles those of :mod:`.state`. The heated depth is the number of top layers that hold a
    particle warmer than COLD_ENTHALPY; work is limited to it plus the stencil reach (deeper
    particles are exactly at 300 K and their neighbours within ~1e-9 K of it). Returns OK, or
    NON_FINITE (with clock.bad = the offending particle) if a rate is NaN/Inf.
    """
    # every call starts from zero fluxes: a column ablated down to the sinks (no longer updated)
    # keeps the flux of its last surface as a mass-loss limit on dt until the next call
    columns.mdot[:] = 0.0
    initial_heated_depth(cfg, particles, clock)
    steps = 0
    while clock.t[()] < t_stop * (1.0 - 1e-14) and steps < max_steps:
        t = clock.t[()]
        depth = working_depth(cfg, sp, columns, clock)
        update_properties(cfg, p, depth, particles, fields, sp, padded)
        surface_rates(t, cfg, p, particles, fields, stencil, columns, sp, padded)
        if cfg.implicit_dark and relaxed(t, cfg, p, particles, fields, columns):  # cooling between pulses
            update_properties(cfg, p, cfg.nz, particles, fields, sp, padded)
            dt = dark_step(t, t_cap, cfg, p, stencil, particles, fields, columns, clock, audit)
            initial_heated_depth(cfg, particles, clock)
            tick(clock, t + dt)
            steps += 1
            continue
        dt = step_bound(t, t_cap, cfg, columns)
        with_conductance = diffusion_may_limit(dt, cfg.m0, depth, sp, particles, fields,
                                               p.dielectric_conductivity if cfg.interval_pairs else math.inf,
                                               2.0 if cfg.mirror_surface else 1.0)
        clock.conductance_steps[()] += with_conductance
        conduction(sp, depth, with_conductance, padded, cfg.serial)
        if cfg.mirror_surface:
            mirror_surface_pairs(with_conductance, cfg, sp, stencil, columns, padded)
        if cfg.interval_pairs:
            dielectric_pairs(with_conductance, cfg, p, depth, sp, padded)
        step_limits(dt, with_conductance, cfg, depth, particles, fields, sp, padded, partials)
        dt, bad = smallest_step(dt, partials)
        if bad >= 0:
            clock.bad[()] = bad
            return NON_FINITE
        deposit(t, dt, cfg, p, particles, fields, columns, audit)
        update_enthalpy(dt, cfg, depth, min(cfg.nz, depth + sp.reach), particles, fields, sp, padded, partials)
        collect_columns(partials, clock, audit)
        evaporate(t + dt, cfg, p, particles, columns, audit)
        phase_explosion(t + dt, cfg, p, particles, columns, audit)
        if cfg.plume_shielding:
            plume_update(dt, cfg, p, columns)
        tick(clock, t + dt)
        steps += 1
    update_properties(cfg, p, cfg.nz, particles, fields, sp, padded)
    return OK
