"""The public face: what ``import bridgevbi`` exposes and costs, and the README's study script."""

import inspect
import re
import subprocess
import sys
from pathlib import Path

import bridgevbi

README = Path(__file__).resolve().parents[1] / "README.md"


def _fresh_modules(statement: str) -> set[str]:
    """Top-level packages a fresh interpreter has loaded after ``statement``."""
    code = f"{statement}; import sys; print(' '.join(sorted({{m.split('.')[0] for m in sys.modules}})))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_every_public_name_resolves_and_nothing_else_is_listed():
    assert sorted(dir(bridgevbi)) == sorted(bridgevbi.__all__)
    for name in bridgevbi.__all__:
        assert getattr(bridgevbi, name) is not None, name
    # the real signature, not a wrapper's (*args, **kwargs)
    assert list(inspect.signature(bridgevbi.simulate).parameters) == ["scenario", "rng"]


def test_import_costs_no_heavy_dependency():
    heavy = {"numba", "matplotlib", "dask", "distributed"}
    assert not heavy & _fresh_modules("import bridgevbi")
    # an events or design job reads traffic tables: no compiler, no plotting
    assert not heavy & _fresh_modules("import bridgevbi.traffic.table")
    assert not heavy & _fresh_modules("import bridgevbi.traffic.events")


def test_readme_study_script_runs(tmp_path):
    """The README's "Python API" script, as a user would run it: a file, two workers."""
    text = README.read_text(encoding="utf-8")
    section = text[text.index("## Python API") :]
    script = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert 'if __name__ == "__main__":' in script
    (tmp_path / "study.py").write_text(script, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "study.py"], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-3000:]
    printed = re.search(
        r"(\d+) events, mean DAF of midspan displacement ([\d.]+), largest ([\d.]+)", done.stdout
    )
    assert printed, done.stdout
    n, mean, largest = int(printed.group(1)), float(printed.group(2)), float(printed.group(3))
    # the README quotes these figures: the study is seeded, so they are reproducible
    claimed = re.search(
        r"It prints `(\d+) events, mean DAF of midspan displacement ([\d.]+), "
        r"largest ([\d.]+)`",
        section,
    )
    assert (n, mean, largest) == (int(claimed.group(1)), float(claimed.group(2)), float(claimed.group(3)))
    assert (tmp_path / "study_chunks").is_dir()
