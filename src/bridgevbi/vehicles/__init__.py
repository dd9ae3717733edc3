"""Vehicles: planar multi-body spring–damper models, their database and their motion.

* :mod:`~bridgevbi.vehicles.model`: :class:`VehicleModel` (M, C, K, contact map, static
  contact forces) and its natural frequencies;
* :mod:`~bridgevbi.vehicles.assembly`: the one routine that assembles bodies, axles and an
  optional fifth wheel into a model;
* :mod:`~bridgevbi.vehicles.builders`: the built-in models by name (moving force, sprung
  mass, quarter car, rigid truck, tractor–semitrailer);
* :mod:`~bridgevbi.vehicles.database`: the vehicle database (package data) and a vehicle
  from a scenario entry;
* :mod:`~bridgevbi.vehicles.kinematics`: a vehicle's position, speed and acceleration in
  time and when it is on the deck.
"""

from bridgevbi._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "GRAVITY": ".model",
        "MODEL_BUILDERS": ".builders",
        "VehicleKinematics": ".kinematics",
        "VehicleModel": ".model",
        "build_vehicle": ".database",
        "characteristic_frequencies": ".model",
        "kinematics_from_spec": ".kinematics",
        "load_vehicle_database": ".database",
        "vehicle_from_database": ".database",
    },
)
