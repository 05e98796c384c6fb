"""The exception hierarchy of osc_gait: every error raised by the package is an ``OscError``.

=========================  =======================  =============================================
class                      also a                   raised for
=========================  =======================  =============================================
``OscError``               ``Exception``            the base class (directly: internal errors only)
``InputError``             ``ValueError``           wrong length, shape or dtype (complex, str,
                                                    bool, object), NaN or inf, a quaternion that is
                                                    not unit, a bad ``reference``, a ``Data`` of
                                                    another model; a ``lock`` naming a coordinate
                                                    the .osim model does not have; a ``Table``
                                                    that cannot be built (lengths, labels, times);
                                                    ``inverse_dynamics`` on a model not imported
                                                    from .osim, with a motion lacking one of the
                                                    model's coordinates, loads on a body the
                                                    model does not have, a bad ``lowpass_hz`` or
                                                    ``time_range``, or a motion the processing
                                                    refuses (too short, not finite); an unknown
                                                    contact law, law parameter or setting key, a
                                                    setting or law parameter out of range or of
                                                    the wrong type, a ``ContactState`` or
                                                    ``ContactEvaluation`` of another contact model
``UnknownNameError``       ``KeyError``             a frame, joint or table column name that does
                                                    not exist (a contact foot's body included)
``ModelFileError``         --                       a file (URDF, .osim, storage .mot/.sto,
                                                    ExternalLoads .xml) that cannot be read or
                                                    written, or is not valid and supported (the
                                                    message names the file, and the line or
                                                    element at fault)
``ModelFileNotFoundError`` ``ModelFileError``,      a file to read that does not exist
                           ``FileNotFoundError``    (``filename`` and ``errno`` are set)
``NumericalError``         --                       a numerical failure: mass matrix not positive
                                                    definite, singular task-space matrix, a QP
                                                    the solver refuses to set up
=========================  =======================  =============================================

The message (``str(e)``) is the Rust library's message.
"""

from __future__ import annotations

__all__ = [
    "OscError",
    "InputError",
    "UnknownNameError",
    "ModelFileError",
    "ModelFileNotFoundError",
    "NumericalError",
]


class OscError(Exception):
    """Base class of every error raised by osc_gait."""


class InputError(OscError, ValueError):
    """An argument does not fit the model: wrong length, shape or dtype, NaN/inf, non-unit quaternion,
    an unknown coordinate to lock, a motion without a column for a coordinate of the model."""


class UnknownNameError(OscError, KeyError):
    """A frame or joint name that the model does not have, or a column a table does not have."""

    def __str__(self) -> str:
        # KeyError shows repr(key); the message is a sentence, shown as it is.
        return str(self.args[0]) if len(self.args) == 1 else super().__str__()


class ModelFileError(OscError):
    """A file (model, storage, ExternalLoads) that cannot be read or written, or is not valid and supported."""


class ModelFileNotFoundError(ModelFileError, FileNotFoundError):
    """A file to read (model, storage, ExternalLoads) that does not exist."""

    def __str__(self) -> str:
        # OSError would format "[Errno 2] ...: 'path'"; the message already names the file.
        return str(self.args[0]) if len(self.args) == 1 else super().__str__()


class NumericalError(OscError):
    """A numerical failure, e.g. a mass matrix that is not positive definite."""
