"""Road surface profiles along each lane's wheel path.

* :mod:`~bridgevbi.road.iso8608`: ISO 8608 random roughness (spectral representation, one
  inverse FFT);
* :mod:`~bridgevbi.road.features`: deterministic irregularities (ramps, steps, bumps,
  sines, measured profiles) and the tyre-patch moving average;
* :mod:`~bridgevbi.road.stored`: realizations stored in a NetCDF file by a study;
* :mod:`~bridgevbi.road.profile`: :class:`RoadProfile`, the sum of the three on one grid,
  built from a scenario's ``road`` section.
"""

from bridgevbi.road.features import feature_elevation
from bridgevbi.road.iso8608 import ISO8608_CLASSES, generate_roughness, iso8608_psd
from bridgevbi.road.profile import RoadProfile, build_road_profile
from bridgevbi.road.stored import read_realizations

__all__ = ["ISO8608_CLASSES", "RoadProfile", "build_road_profile", "feature_elevation",
           "generate_roughness", "iso8608_psd", "read_realizations"]
