"""The bridge as a modal model: frequencies, damping and mass-normalised shapes along each lane.

* :mod:`~bridgevbi.bridge.modal`: :class:`ModalBridge`, the arrays the solver reads (mode
  shapes and slopes per lane, moment shapes, influence lines) and their NetCDF form;
* :mod:`~bridgevbi.bridge.normalisation`: the orthonormality check, the mass per span it
  implies, and moment shapes from influence lines when a file gives none;
* :mod:`~bridgevbi.bridge.damping`: Rayleigh damping ratios from two anchor frequencies;
* :mod:`~bridgevbi.bridge.beam`: the built-in multi-span Euler–Bernoulli beam (finite
  elements, eigen-solved with scipy);
* :mod:`~bridgevbi.bridge.modal_import`: imported modal models (NetCDF or CSV), validated;
* :mod:`~bridgevbi.bridge.build`: the bridge of a scenario's ``bridge`` section, cached.
"""

from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.bridge.build import build_bridge
from bridgevbi.bridge.damping import with_rayleigh_damping
from bridgevbi.bridge.modal import RESPONSES, ModalBridge
from bridgevbi.bridge.modal_import import from_dataset, load_modal_file

__all__ = ["RESPONSES", "ModalBridge", "beam_modal_model", "build_bridge", "from_dataset",
           "load_modal_file", "with_rayleigh_damping"]
