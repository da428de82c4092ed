"""A design study (``blastlab study STUDY.toml``), here or on a Dask cluster.

Here, on every core::

    import blastlab
    answer = blastlab.study("studies/cladding.toml")

On a cluster the lab already runs (``dask.distributed``)::

    from dask.distributed import Client
    answer = blastlab.study("studies/cladding.toml", client=Client("tcp://scheduler:8786"))

Each round of the study's ensembles is a list of runs, each run's task a few kilobytes of
bytes whole in themselves (the threats, the lengths, the substrate, the drawn foam): a
worker needs neither the study file nor the material files, only the ``blastlab`` package.
``blastlab._blastlab.study_run`` makes a run without the interpreter lock, so a worker's
threads run in parallel. The answer is assembled in Rust from the runs in the draws' order:
the same bytes wherever they ran. A worker lost mid-study is Dask's to recover (its tasks
are run again elsewhere; ``retries`` covers a task that failed with it).

Also ``python -m blastlab._study STUDY.toml --dask ADDRESS [--out DIR] [--json]
[--cache DIR | --no-cache]``, which ``blastlab study --dask`` runs.
"""

from __future__ import annotations

import json
import os
import sys
from typing import Any, Optional

from . import _blastlab


def _run(task: bytes) -> bytes:
    """One run on a worker (picklable by reference: ``blastlab._study._run``)."""
    return _blastlab.study_run(task)


def _default_cache(path: str) -> str:
    return os.path.join(os.path.dirname(os.path.abspath(path)), ".blastlab-cache")


def plan(path: "str | os.PathLike[str]", cache: Any = True) -> "_blastlab.StudyPlan":
    """The study's plan; ``cache``: True (``.blastlab-cache`` beside the study file), a
    folder, or False (keep no runs)."""
    path = os.fspath(path)
    if cache is True:
        where: Optional[str] = _default_cache(path)
    elif cache is False or cache is None:
        where = None
    else:
        where = os.fspath(cache)
    return _blastlab.StudyPlan(path, where)


def run(p: "_blastlab.StudyPlan", client: Any = None, retries: int = 3) -> None:
    """Make the plan's runs: here, or on the Dask ``client``'s cluster round by round."""
    if client is None:
        p.run_here()
        return
    while True:
        tasks = p.tasks()
        if not tasks:
            return
        futures = client.map(_run, tasks, pure=True, retries=retries)
        p.feed(client.gather(futures))


def study(
    path: "str | os.PathLike[str]",
    client: Any = None,
    out: "Optional[str | os.PathLike[str]]" = None,
    cache: Any = True,
) -> dict:
    """The study's answer (the command's ``--json``, as a dict); with ``out``, study.json,
    study.txt, runs.csv and the charts written into that folder."""
    p = plan(path, cache)
    run(p, client)
    if out is not None:
        p.write(os.fspath(out))
    return json.loads(p.answer_json())


def main(argv: "list[str]") -> int:
    import argparse
    import time

    ap = argparse.ArgumentParser(prog="python -m blastlab._study")
    ap.add_argument("study")
    ap.add_argument("--dask", metavar="ADDRESS")
    ap.add_argument("--out")
    ap.add_argument("--cache")
    ap.add_argument("--no-cache", action="store_true")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    client = None
    if a.dask:
        try:
            from dask.distributed import Client
        except ImportError as e:
            print(f"--dask: {e}", file=sys.stderr)
            return 3
        try:
            client = Client(a.dask, timeout="10s")
        except (OSError, TimeoutError) as e:
            print(f"--dask {a.dask}: no scheduler answers there ({e})", file=sys.stderr)
            return 2
    started = time.monotonic()
    try:
        p = plan(a.study, False if a.no_cache else (a.cache or True))
        run(p, client)
        if a.out:
            written = p.write(a.out)
    except _blastlab.BadInput as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if a.json:
        print(p.answer_json())
    else:
        sys.stdout.write(p.text())
        if a.out:
            print(f"\nwritten to {written}/: study.json, study.txt, runs.csv, charts (SVG)")
    where = f" on {a.dask}" if a.dask else ""
    print(
        f"runs: {p.made} made{where}, {p.kept} from the cache; {time.monotonic() - started:.2f} s",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
