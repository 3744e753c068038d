"""The installed package's version, read once from its metadata (a module of its own, so that
the run-file writers and the command line need not import the package's face)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sonarsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
