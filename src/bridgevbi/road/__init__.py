"""Road surface profiles along each lane's wheel path.

* :mod:`~bridgevbi.road.iso8608`: ISO 8608 random roughness (spectral representation, one
  inverse FFT);
* :mod:`~bridgevbi.road.features`: deterministic irregularities (ramps, steps, bumps,
  sines, measured profiles) and the tyre-patch moving average;
* :mod:`~bridgevbi.road.stored`: realizations stored in a NetCDF file by a study;
* :mod:`~bridgevbi.road.profile`: :class:`RoadProfile`, the sum of the three on one grid,
  built from a scenario's ``road`` section.
"""

from typing import TYPE_CHECKING

from bridgevbi._lazy import lazy_exports

if TYPE_CHECKING:
    # the lazy names below as a type checker sees them (nothing is imported at run time)
    from bridgevbi.road.features import feature_elevation as feature_elevation
    from bridgevbi.road.iso8608 import ISO8608_CLASSES as ISO8608_CLASSES
    from bridgevbi.road.iso8608 import generate_roughness as generate_roughness
    from bridgevbi.road.iso8608 import iso8608_psd as iso8608_psd
    from bridgevbi.road.profile import RoadProfile as RoadProfile
    from bridgevbi.road.profile import build_road_profile as build_road_profile
    from bridgevbi.road.stored import read_realizations as read_realizations

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "ISO8608_CLASSES": ".iso8608",
        "RoadProfile": ".profile",
        "build_road_profile": ".profile",
        "feature_elevation": ".features",
        "generate_roughness": ".iso8608",
        "iso8608_psd": ".iso8608",
        "read_realizations": ".stored",
    },
)
