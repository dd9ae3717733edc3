"""Monte Carlo DAF studies: many events solved in parallel and reduced to samples.

- :func:`run_samples` fans a list of scenarios out (in-process, on a local dask cluster or
  on an external scheduler), in resumable chunk files, with one reproducible roughness
  seed per sample; :func:`combine_chunks` and :func:`combine_histories` read its folder.
- :func:`summarize_event` reduces one simulated event to its peaks, DAFs and metadata;
  :func:`select_time_history` keeps the histories of a representative event.
"""

from bridgevbi.study.runner import (
                                    SampleError,
                                    combine_chunks,
                                    combine_histories,
                                    run_samples,
                                    sample_seeds,
)
from bridgevbi.study.summary import select_time_history, summarize_event

__all__ = ["SampleError", "combine_chunks", "combine_histories", "run_samples", "sample_seeds",
           "select_time_history", "summarize_event"]
