"""Errors sonarsim raises for bad input: all derive from dyncov.errors.InputError (the neutral
base the command line catches), and so from ValueError."""

from dyncov.errors import InputError


class SonarsimInputError(InputError):
    """An argument to a sonarsim function is out of range, of the wrong shape or not finite."""


class ScenarioError(SonarsimInputError):
    """A scenario file or value is invalid; the message names the key, the value and the fix."""
