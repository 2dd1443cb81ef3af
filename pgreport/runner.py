"""Running a study: cases in parallel (local processes or a Dask cluster),
each stored the moment it finishes, so a rerun or a resumed run recomputes
only what is missing."""
from __future__ import annotations

import hashlib
import json
import os
import queue
import sys
import tempfile
from collections.abc import Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from . import __version__
from .analyses import compute_case
from .results import MANIFEST, StudyResults, load_results
from .store import case_path, clean_temporary_files, is_complete, read_case, write_case
from .study import Case, Study
from .summary import model_info

__all__ = ["case_payloads", "run_study"]

#: Bumped when stored results change meaning: old files are then recomputed.
RESULTS_SCHEMA = 1


def _versions() -> dict[str, str]:
    from . import _core

    import numpy

    return {"pgreport": __version__, "ceres": _core.ceres_version(), "numpy": numpy.__version__,
            "python": sys.version.split()[0], "results_schema": str(RESULTS_SCHEMA)}


def _validation(case: Case) -> dict[str, Any] | None:
    return None if case.validation is None else case.validation.model_dump()


def case_payloads(study: Study) -> list[dict[str, Any]]:
    """Plain-data work items; ``key`` hashes everything the result depends on."""
    versions = _versions()
    payloads = []
    for case in study.all_cases():
        content = {"parameters": case.params.to_dict(), "settings": case.settings.model_dump(),
                   "validation": _validation(case),
                   "pgreport": versions["pgreport"], "schema": RESULTS_SCHEMA}
        key = hashlib.sha256(json.dumps(content, sort_keys=True, default=str).encode()).hexdigest()[:20]
        payloads.append({**content, "key": key, "study": case.study, "index": case.index,
                         "label": case.label, "values": [list(v) for v in case.values],
                         "versions": versions})
    return payloads


def _write_manifest(out: Path, study: Study, payloads: list[dict[str, Any]]) -> None:
    manifest = {
        "name": study.name,
        "source": study.source,
        "spec": study.spec.model_dump(mode="json", by_alias=True),
        "base_parameters": study.base.to_dict(),
        "model": model_info(study.base),
        "versions": payloads[0]["versions"] if payloads else _versions(),
        "cases": [{k: p[k] for k in ("study", "index", "label", "values", "key")} for p in payloads],
    }
    fd, tmp = tempfile.mkstemp(dir=out, prefix=".study.", suffix=".json")
    with os.fdopen(fd, "w") as fh:
        json.dump(manifest, fh, indent=1, default=str)
    os.replace(tmp, out / MANIFEST)


def _worker(payload: dict[str, Any], progress_queue: Any = None) -> tuple[dict[str, Any], dict[str, Any]]:
    def progress(analysis: str, done: int) -> None:
        if progress_queue is not None:
            progress_queue.put((payload["key"], analysis, done))
    return compute_case(payload, progress)


class _Progress:
    """Cases and points on one tqdm bar (stderr)."""

    def __init__(self, total: int, enabled: bool) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=total, unit="case", disable=not enabled, file=sys.stderr,
                        dynamic_ncols=True, desc="cases")
        self.points: dict[str, int] = {}

    def point(self, key: str, analysis: str, done: int) -> None:
        self.points[key] = done
        self.bar.set_postfix_str(f"{analysis} points {sum(self.points.values())}")

    def case_done(self, key: str) -> None:
        self.points.pop(key, None)
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _run_local(pending: list[dict[str, Any]], jobs: int, bar: _Progress) -> Iterator[tuple[dict, dict]]:
    if jobs <= 1:
        for p in pending:
            yield compute_case(p, lambda a, n, key=p["key"]: bar.point(key, a, n))
        return
    ctx = get_context("spawn")
    with ctx.Manager() as manager:
        progress_queue = manager.Queue()
        pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)
        try:
            futures: set[Future] = {pool.submit(_worker, p, progress_queue) for p in pending}
            while futures:
                done, futures = wait(futures, timeout=0.25, return_when=FIRST_COMPLETED)
                _drain(progress_queue, bar)
                for f in done:
                    yield f.result()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


def _drain(progress_queue: Any, bar: _Progress) -> None:
    while True:
        try:
            key, analysis, n = progress_queue.get_nowait()
        except queue.Empty:
            return
        bar.point(key, analysis, n)


def _run_dask(pending: list[dict[str, Any]], scheduler: str) -> Iterator[tuple[dict, dict]]:
    from distributed import Client, as_completed

    with Client(scheduler, timeout="30s") as client:
        futures = client.map(compute_case, pending, key=[f"pgreport-{p['key']}" for p in pending], pure=False)
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)


def run_study(study: Study, out: str | Path | None = None, jobs: int | None = None,
              scheduler: str | None = None, progress: bool = True,
              retry_failed: bool = False) -> StudyResults:
    """Compute every case not already stored in OUT/results; return all results.

    An interrupted run (Ctrl-C, or a killed process) loses only the cases
    that were running: each finished case is already on disk.
    """
    out = Path(out if out is not None else study.spec.report.output)
    out.mkdir(parents=True, exist_ok=True)
    clean_temporary_files(out)
    payloads = case_payloads(study)
    _write_manifest(out, study, payloads)
    pending = [p for p in payloads if not _reusable(out, p, retry_failed)]
    bar = _Progress(len(pending), progress)
    jobs = jobs if jobs is not None else max(1, min(len(pending), os.cpu_count() or 1))
    stream: Iterable[tuple[dict, dict]] = (
        _run_dask(pending, scheduler) if scheduler else _run_local(pending, jobs, bar))
    try:
        for attrs, data in stream:
            write_case(case_path(out, attrs["study"], attrs["key"]), attrs, data)
            bar.case_done(attrs["key"])
    finally:
        bar.close()
    return load_results(out)


def _reusable(out: Path, payload: dict[str, Any], retry_failed: bool) -> bool:
    path = case_path(out, payload["study"], payload["key"])
    if not is_complete(path):
        return False
    return not (retry_failed and read_case(path)["attrs"].get("status") != "ok")
