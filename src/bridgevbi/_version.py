"""The installed package's version (``0.0.0+unknown`` in a source tree without installation)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("bridgevbi")
except PackageNotFoundError:
    __version__ = "0.0.0+unknown"
