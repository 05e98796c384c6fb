"""The exception hierarchy of osc_gait: every error raised by the package is an ``OscError``.

=========================  =======================  =============================================
class                      also a                   raised for
=========================  =======================  =============================================
``OscError``               ``Exception``            the base class (directly: internal errors only)
``InputError``             ``ValueError``           wrong length, shape or dtype (complex, str,
                                                    bool, object), NaN or inf, a quaternion that is
                                                    not unit, a bad ``reference``, a ``Data`` of
                                                    another model
``UnknownNameError``       ``KeyError``             a frame or joint name the model does not have
``ModelFileError``         --                       a model file that cannot be read or is not a
                                                    valid, supported URDF (the message names the
                                                    file, and the line or element at fault)
``ModelFileNotFoundError`` ``ModelFileError``,      a model file that does not exist (``filename``
                           ``FileNotFoundError``    and ``errno`` are set)
``NumericalError``         --                       a numerical failure: mass matrix not positive
                                                    definite, singular task-space matrix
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
    """An argument does not fit the model: wrong length, shape or dtype, NaN/inf, non-unit quaternion."""


class UnknownNameError(OscError, KeyError):
    """A frame or joint name that the model does not have."""

    def __str__(self) -> str:
        # KeyError shows repr(key); the message is a sentence, shown as it is.
        return str(self.args[0]) if len(self.args) == 1 else super().__str__()


class ModelFileError(OscError):
    """A model file that cannot be read or does not describe a valid, supported model."""


class ModelFileNotFoundError(ModelFileError, FileNotFoundError):
    """A model file that does not exist."""

    def __str__(self) -> str:
        # OSError would format "[Errno 2] ...: 'path'"; the message already names the file.
        return str(self.args[0]) if len(self.args) == 1 else super().__str__()


class NumericalError(OscError):
    """A numerical failure, e.g. a mass matrix that is not positive definite."""
