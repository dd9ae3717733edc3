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

from typing import TYPE_CHECKING

from bridgevbi._lazy import lazy_exports

if TYPE_CHECKING:
    # the lazy names below as a type checker sees them (nothing is imported at run time)
    from bridgevbi.bridge.beam import beam_modal_model as beam_modal_model
    from bridgevbi.bridge.build import build_bridge as build_bridge
    from bridgevbi.bridge.damping import with_rayleigh_damping as with_rayleigh_damping
    from bridgevbi.bridge.modal import RESPONSES as RESPONSES
    from bridgevbi.bridge.modal import ModalBridge as ModalBridge
    from bridgevbi.bridge.modal_import import from_dataset as from_dataset
    from bridgevbi.bridge.modal_import import load_modal_file as load_modal_file

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "ModalBridge": ".modal",
        "RESPONSES": ".modal",
        "beam_modal_model": ".beam",
        "build_bridge": ".build",
        "from_dataset": ".modal_import",
        "load_modal_file": ".modal_import",
        "with_rayleigh_damping": ".damping",
    },
)
