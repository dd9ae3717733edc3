"""The random streams of a study, all spawned from the one study seed.

Every random number of a Monte Carlo study comes from ``numpy.random.SeedSequence(study_seed,
spawn_key=...)`` with a spawn key that starts with the stream's number, so that no two
streams share random numbers and each stream's values depend only on the study seed and on
the position of what they seed (a traffic stream, a sample, a roughness realization), not
on the number of workers, chunks or other streams:

========== ================= ====================================================================
stream     spawn key          seeds
========== ================= ====================================================================
traffic    ``(0, t)``        traffic stream ``t`` of ``n`` (:func:`traffic_seed`, an integer)
solve      ``(1, i)``        the roughness of sample ``i`` generated in the solve itself
                             (:func:`sample_seeds`; a study without the roughness stage)
roughness  ``(2, b, c, r)``  realization ``r`` of ISO 8608 class rank ``c`` (A = 0 ... H = 7) on
                             bridge number ``b`` (:func:`roughness_seed`)
lifetime   ``(3, b)``        the traffic of block ``b`` of the lifetime record
                             (:func:`lifetime_block_seed`, a 128-bit integer) and ``(3, b, 1)``
                             its fatigue draws (:func:`lifetime_draw_rng`)
lt_solve   ``(4, k, i)``     the road roughness of sample ``i`` of the lifetime solves on bridge
                             number ``k`` (the root of :func:`lifetime_solve_root`): every
                             kept event and class crosses a surface of its own
lt_stats   ``(5, k)``        the bootstraps of bridge ``k``'s lifetime statistics
                             (:func:`lifetime_statistics_rng`)
========== ================= ====================================================================

The spawn keys are those of ``SeedSequence(study_seed).spawn(...)`` (the children of a
spawned sequence carry the parent's key plus their index); they are written out directly so
that a value does not depend on how often a sequence was spawned before.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgevbi.road.iso8608 import ISO8608_CLASSES


@dataclass(frozen=True)
class SeedStream:
    """One named random stream of a study.

    Attributes
    ----------
    name : str
        The stream's name (``traffic``, ``solve``, ``roughness``).
    spawn_key : tuple of int
        Spawn-key prefix of the stream under the study seed.
    doc : str
        What the stream seeds.
    """

    name: str
    spawn_key: tuple[int, ...]
    doc: str

    def root(self, study_seed: int) -> np.random.SeedSequence:
        """The stream's root sequence under ``study_seed``."""
        return np.random.SeedSequence(int(study_seed), spawn_key=self.spawn_key)

    def child(self, study_seed: int, *key: int) -> np.random.SeedSequence:
        """The sequence of spawn key ``spawn_key + key`` under ``study_seed``."""
        return np.random.SeedSequence(int(study_seed), spawn_key=self.spawn_key + tuple(int(k) for k in key))


#: Traffic stream ``t`` of a study: ``(0, t)``.
TRAFFIC = SeedStream(
    "traffic", (0,), "the sampler of traffic stream t (spawn key (0, t)), as one integer seed"
)
#: Sample ``i`` of the solve stage: ``(1, i)``.
SOLVE = SeedStream(
    "solve",
    (1,),
    "the roughness of sample i generated in the solve (spawn key (1, i)); "
    "unused by a sample that crosses a stored realization",
)
#: Roughness realization ``r`` of class rank ``c`` on bridge ``b``: ``(2, b, c, r)``.
ROUGHNESS = SeedStream(
    "roughness",
    (2,),
    "realization r of the ISO 8608 class of rank c on bridge b (spawn key (2, b, c, r)), the roughness stage",
)

#: Block ``b`` of a lifetime record: ``(3, b)``.
LIFETIME = SeedStream(
    "lifetime",
    (3,),
    "the traffic of block b of the lifetime record (spawn key (3, b), as one integer seed) "
    "and its fatigue draws (spawn key (3, b, 1))",
)

#: The lifetime solves of bridge ``k``: ``(4, k)``, sample ``i`` ``(4, k, i)``.
LIFETIME_SOLVE = SeedStream(
    "lt_solve",
    (4,),
    "the road roughness of sample i of the lifetime solves on bridge k (spawn key (4, k, i))",
)
#: The lifetime statistics of bridge ``k``: ``(5, k)``.
LIFETIME_STATISTICS = SeedStream(
    "lt_stats", (5,), "the bootstraps of the lifetime statistics of bridge k (spawn key (5, k))"
)

#: All streams, by name.
STREAMS = {s.name: s for s in (TRAFFIC, SOLVE, ROUGHNESS, LIFETIME, LIFETIME_SOLVE, LIFETIME_STATISTICS)}


def lifetime_block_seed(study_seed: int, block: int) -> int:
    """Integer seed of the sampler of block ``block`` of the lifetime record: the same
    traffic crosses every bridge, and a block's traffic does not depend on how many
    blocks the record has.  128 bits (four words of the block's sequence), so that no two
    days of a long record draw the same traffic (32 bits would give a 7 % chance of a
    repeated day among 25 000)."""
    words = LIFETIME.child(study_seed, block).generate_state(4, dtype=np.uint32)
    return int(sum(int(w) << (32 * i) for i, w in enumerate(words)))


def lifetime_solve_root(study_seed: int, bridge_index: int) -> np.random.SeedSequence:
    """The ``seed`` of :func:`bridgevbi.study.run_samples` for bridge ``bridge_index``'s
    lifetime solves: sample i draws its roughness from spawn key (4, k, i)."""
    return LIFETIME_SOLVE.child(study_seed, bridge_index)


def lifetime_statistics_rng(study_seed: int, bridge_index: int) -> np.random.Generator:
    """The generator of bridge ``bridge_index``'s lifetime bootstraps (spawn key (5, k))."""
    return np.random.default_rng(LIFETIME_STATISTICS.child(study_seed, bridge_index))


def lifetime_draw_rng(study_seed: int, block: int) -> np.random.Generator:
    """The generator of block ``block``'s fatigue draws (spawn key (3, b, 1))."""
    return np.random.default_rng(LIFETIME.child(study_seed, block, 1))


def traffic_seed(study_seed: int, index: int, n_streams: int) -> int:
    """Integer seed of traffic stream ``index`` (of ``n_streams``) of a study.

    Parameters
    ----------
    study_seed : int
        The study seed.
    index : int
        Position of the stream in the study's ``traffic`` list.
    n_streams : int
        Number of streams (checked only: the seed does not depend on it).

    Returns
    -------
    int
        The first 32-bit word of the stream's :data:`TRAFFIC` sequence.
    """
    if not 0 <= int(index) < int(n_streams):
        raise IndexError(f"traffic stream {index} of {n_streams}")
    return int(TRAFFIC.child(study_seed, index).generate_state(1, dtype=np.uint32)[0])


def solve_root(study_seed: int) -> np.random.SeedSequence:
    """The root of the :data:`SOLVE` stream, the ``seed`` the solve stage gives
    :func:`bridgevbi.study.run_samples`."""
    return SOLVE.root(study_seed)


def sample_seeds(seed, n: int) -> list[np.random.SeedSequence]:
    """The child seed sequence of each of ``n`` samples.

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The study seed of :func:`bridgevbi.study.run_samples` (the solve stage gives the
        :data:`SOLVE` root).
    n : int
        Number of samples.

    Returns
    -------
    list of numpy.random.SeedSequence
        Equal to ``SeedSequence(seed).spawn(n)``; built from the entropy and spawn key
        directly, so that it does not depend on how often ``seed`` was spawned before.
    """
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    return [
        np.random.SeedSequence(root.entropy, spawn_key=tuple(root.spawn_key) + (i,), pool_size=root.pool_size)
        for i in range(n)
    ]


def realization_spawn_key(bridge_index: int, road_class: str, realization: int) -> tuple[int, ...]:
    """Spawn key of a roughness realization's seed under the study seed (:data:`ROUGHNESS`);
    the class enters by its ISO 8608 rank (A = 0 ... H = 7)."""
    rank = list(ISO8608_CLASSES).index(str(road_class).strip().upper())
    return ROUGHNESS.spawn_key + (int(bridge_index), rank, int(realization))


def roughness_seed(
    study_seed: int, bridge_index: int, road_class: str, realization: int
) -> np.random.SeedSequence:
    """The seed sequence of a roughness realization (:func:`realization_spawn_key`)."""
    return np.random.SeedSequence(
        int(study_seed), spawn_key=realization_spawn_key(bridge_index, road_class, realization)
    )
