"""Errors sonarsim raises for bad input. All are ValueError subclasses."""

from dyncov.errors import DyncovInputError


class SonarsimInputError(DyncovInputError):
    """An argument to a sonarsim function is out of range, of the wrong shape or not finite."""


class ScenarioError(SonarsimInputError):
    """A scenario file or value is invalid; the message names the key, the value and the fix."""
