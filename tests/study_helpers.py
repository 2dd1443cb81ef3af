"""Helpers shared by the study and report tests."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import yaml

STUDIES = Path(__file__).parent / "studies"
PGREPORT = Path(sys.executable).parent / "pgreport"


def small_study(tmp_path: Path, **changes) -> Path:
    """Copy of tests/studies/small.yaml with top-level changes, output in tmp_path."""
    data = yaml.safe_load((STUDIES / "small.yaml").read_text())
    data["report"]["output"] = str(tmp_path / "out")
    data.update(changes)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return path


def run_cli(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([str(PGREPORT), *args], capture_output=True, text=True, timeout=timeout)
