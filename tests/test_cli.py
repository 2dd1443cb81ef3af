import subprocess
import sys
from pathlib import Path

PGREPORT = Path(sys.executable).parent / "pgreport"


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(PGREPORT), *args], capture_output=True, text=True, timeout=120)


def test_model_summary_prints_derived_quantities():
    r = run("model")
    assert r.returncode == 0, r.stderr
    for text in ("omega_n [rad/s]", "Natural frequencies", "X_sd1", "beyond the backlash"):
        assert text in r.stdout


def test_model_summary_with_override():
    r = run("model", "T_h=500")
    assert r.returncode == 0, r.stderr
    assert "T_h" in r.stdout.split("Derived")[0]


def test_bad_override_exits_2_and_names_the_field():
    r = run("model", "m_p=-1")
    assert r.returncode == 2
    assert "m_p" in r.stderr and "Traceback" not in r.stderr
    r = run("model", "k_sp_mean=1")
    assert r.returncode == 2 and "k_sp_mean" in r.stderr and "Traceback" not in r.stderr
