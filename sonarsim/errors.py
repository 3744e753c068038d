"""Every error sonarsim raises for bad input, in one place. All derive from
dyncov.errors.InputError (the neutral base the command line catches), and so from ValueError:

- SonarsimInputError: an argument out of range, of the wrong shape or not finite;
- ScenarioError: a scenario file or value (the message names the key, the value and the fix);
- RunFileError: a file that is not a sonarsim run file (of either kind) or sweep index, of an
  unknown layout version, or damaged;
- SweepSpecError: a sweep spec (the message names the key).
"""

from dyncov.errors import InputError


class SonarsimInputError(InputError):
    """An argument to a sonarsim function is out of range, of the wrong shape or not finite."""


class ScenarioError(SonarsimInputError):
    """A scenario file or value is invalid; the message names the key, the value and the fix."""


class RunFileError(SonarsimInputError):
    """A file is not a sonarsim run file (line or plane) or sweep index, has an unknown layout
    version, or is damaged."""


class SweepSpecError(SonarsimInputError):
    """A sweep spec is invalid; the message names the key."""
