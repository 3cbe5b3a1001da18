"""twmock.from_yt: a Snapshot from a yt dataset's particles (yt is
optional: Debian's python3-yt; imported only when called)."""

import numpy as np

# twcore/units.hpp: IAU 2015 nominal values, the readers' conversions.
CM_PER_KPC = 3.0856775814913673e21
G_PER_MSUN = 1.988409870698051e33
CM_PER_S_PER_KMS = 1.0e5


def from_yt(ds, ptype="PartType4", centre=None, radius=None):
    """A Snapshot from the particles of one type of a yt dataset.

    Parameters
    ----------
    ds : yt Dataset
        What ``yt.load`` returned (Gadget/AREPO/GIZMO HDF5, EAGLE, tipsy,
        RAMSES, ...), with the units yt gave it (pass ``unit_base`` to
        ``yt.load`` for files whose units yt cannot know).
    ptype : str, default "PartType4"
        The yt particle type (tipsy: "Stars", RAMSES: "star" or "io").
    centre, radius : optional
        A sphere to keep (``ds.sphere(centre, radius)``: a yt centre such
        as a unyt array, ``(values, "kpc")`` or "max", and a radius such as
        ``(30, "kpc")``); both or neither (then every particle).

    Returns
    -------
    Snapshot
        Positions in physical kpc, velocities in km/s and masses in Msun
        (yt's values in cgs, divided by twmock's kpc and Msun), used as
        given (call to_disk_frame()). type is 4.

    Raises
    ------
    ValueError
        Only one of centre and radius, a particle type the dataset lacks,
        or no particles in the region.
    """
    from ._twmock import Snapshot

    if (centre is None) != (radius is None):
        raise ValueError("twmock.from_yt: give both centre and radius (a sphere), or neither (every particle)")
    ds.index  # yt lists a dataset's particle types once its index is built
    if ptype not in getattr(ds, "particle_types", (ptype,)):
        raise ValueError("twmock.from_yt: particle type %r: the dataset has %s" % (ptype, sorted(ds.particle_types)))
    region = ds.all_data() if centre is None else ds.sphere(centre, radius)
    # Through cgs with twmock's own kpc and Msun (twcore/units.hpp, IAU 2015),
    # as its readers convert: yt's Msun (1.98841586e33 g) is 3e-6 larger.
    # "cm" is physical in yt (comoving lengths are "cmcm").
    pos = np.asarray(region[ptype, "particle_position"].to("cm").d) / CM_PER_KPC
    vel = np.asarray(region[ptype, "particle_velocity"].to("cm/s").d) / CM_PER_S_PER_KMS
    mass = np.asarray(region[ptype, "particle_mass"].to("g").d) / G_PER_MSUN
    if len(mass) == 0:
        raise ValueError("twmock.from_yt: no %s particles in the region" % ptype)
    return Snapshot.from_arrays(pos, vel, mass)
