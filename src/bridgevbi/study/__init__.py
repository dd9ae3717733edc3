"""Monte Carlo DAF studies: many events solved in parallel and reduced to samples.

- :func:`run_samples` fans a list of scenarios out (in-process, on a local dask cluster or
  on an external scheduler), in resumable chunk files, with one reproducible roughness
  seed per sample (:func:`sample_seeds`); :func:`combine_chunks` and
  :func:`combine_histories` read its folder.
- :func:`summarize_event` reduces one simulated event to its peaks, DAFs and metadata;
  :func:`select_time_history` keeps the histories of a representative event.

The rooms of the solve stage: :mod:`~bridgevbi.study.runner` (the driver),
:mod:`~bridgevbi.study.chunks` (chunk store), :mod:`~bridgevbi.study.cluster` (dask),
:mod:`~bridgevbi.study.timing`, :mod:`~bridgevbi.study.provenance`,
:mod:`~bridgevbi.study.seeds` (the random streams), :mod:`~bridgevbi.study.design`
(``design.json``) and :mod:`~bridgevbi.study.lean` (a sample without the event Dataset).
"""

from bridgevbi._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "SampleError": ".runner",
        "combine_chunks": ".chunks",
        "combine_histories": ".chunks",
        "run_samples": ".runner",
        "sample_seeds": ".seeds",
        "select_time_history": ".summary",
        "summarize_event": ".summary",
    },
)
