"""Errors raised for invalid user input.

Every check of a scenario, a modal file, a road profile or a vehicle definition raises
:class:`ScenarioError`, whose message names the offending key (as a dotted path such as
``vehicles[2].speed``) and the form that was expected.  The command-line interface turns it
into a one-line message and a non-zero exit status, so users never see a traceback from
inside numpy for a typing mistake in their YAML.
"""

from __future__ import annotations

import os
import warnings


class ScenarioError(ValueError):
    """Invalid input, with the key path that is wrong and what was expected.

    Parameters
    ----------
    key : str
        Dotted path of the offending entry, e.g. ``"road.features[0].height"``.
    message : str
        What was expected, e.g. ``"expected a finite number [m]"``.
    """

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.message = message
        super().__init__(f"{key}: {message}" if key else message)

    def __reduce__(self) -> tuple[type[ScenarioError], tuple[str, str]]:
        # so that the error survives pickling back from a dask worker
        return (type(self), (self.key, self.message))


class InputWarning(UserWarning):
    """Input that can mean something but is doubtful (a coarse time step, a vehicle that
    never reaches the deck, an implausible stiffness): the run goes on and the warning says
    why, naming the key, with the usual range. The command line prints it as one line
    ``warning: <key>: <why>``."""


def warn_input(key: str, message: str, category: type[Warning] = InputWarning) -> None:
    """Issue an :class:`InputWarning` ``"<key>: <message>"``."""
    warnings.warn(f"{key}: {message}" if key else message, category, stacklevel=3)


class OutputError(RuntimeError):
    """A result could not be written (disk full, read-only or forbidden folder). Nothing
    was left behind: the temporary file is removed and an earlier file of the same name
    is untouched. The message is one line: the file and the reason."""

    def __init__(self, path: str | os.PathLike[str], reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"cannot write {path}: {reason}")

    def __reduce__(self) -> tuple[type[OutputError], tuple[str, str]]:
        return (type(self), (self.path, self.reason))
