"""OpenSim experiment files: storage files (.mot/.sto) as tables, ExternalLoads files.

::

    import osc_gait as osc
    from osc_gait import io

    motion = io.read_storage("subject01_walk1_ik.mot")     # Table: .time, .labels, .to_numpy()
    grf = io.read_external_loads("subject01_walk1_grf.xml") # with its data file, found next to it
    model = osc.Model.from_osim("subject01_simbody.osim")
    tau = osc.inverse_dynamics(model, motion, grf, lowpass_hz=6.0, time_range=(0.5, 2.0))
    io.write_storage("id.sto", tau)

A ``Table`` holds what its file held: angles stay in degrees when ``in_degrees`` is true
(``inverse_dynamics`` converts the rotational coordinates itself). ``Table.to_pandas()`` needs
pandas, which osc_gait does not install.

Errors: a file that does not exist raises ``ModelFileNotFoundError`` (a ``FileNotFoundError``),
a malformed one ``ModelFileError`` naming the file and line; a ``Table`` built from bad arrays
raises ``InputError``, an unknown column ``UnknownNameError`` (a ``KeyError``).
"""

from __future__ import annotations

from ._osc import (
    ExternalForce,
    ExternalLoads,
    Table,
    read_external_loads,
    read_storage,
    write_storage,
)

__all__ = [
    "Table",
    "read_storage",
    "write_storage",
    "ExternalLoads",
    "ExternalForce",
    "read_external_loads",
]
