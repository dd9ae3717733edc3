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

from bridgevbi.vehicles.builders import MODEL_BUILDERS
from bridgevbi.vehicles.database import (
           build_vehicle,
           load_vehicle_database,
           vehicle_from_database,
)
from bridgevbi.vehicles.kinematics import VehicleKinematics, kinematics_from_spec
from bridgevbi.vehicles.model import GRAVITY, VehicleModel, characteristic_frequencies

__all__ = ["GRAVITY", "MODEL_BUILDERS", "VehicleKinematics", "VehicleModel", "build_vehicle",
           "characteristic_frequencies", "kinematics_from_spec", "load_vehicle_database",
           "vehicle_from_database"]
