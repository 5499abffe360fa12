"""dtcheck.verify and dtcheck.scene: the JSON reports of the CLI as dicts."""

from pathlib import Path

import pytest

import dtcheck

ROOT = Path(__file__).resolve().parents[2]


def test_verify_certifies_the_note():
    report = dtcheck.verify(ROOT / "derivation" / "surface-tension.deriv", points=4)
    assert report["result"]["of"] == "rhs of 1.9"
    assert report["result"]["certified"] is True
    assert {s["verdict"] for s in report["steps"]} <= {"certified", "given"}
    assert any(f["subject"] == "σ > 0" for f in report["findings"])


def test_verify_refutes_a_wrong_twin(tmp_path):
    wrong = sorted((ROOT / "derivation" / "examples").glob("*wrong*.deriv"))
    assert wrong
    report = dtcheck.verify(wrong[0], points=4)
    assert "refuted" in {s["verdict"] for s in report["steps"]}


def test_verify_names_the_line_of_a_parse_error(tmp_path):
    bad = tmp_path / "bad.deriv"
    bad.write_text("symbol x\nstep 1 oops\n")
    with pytest.raises(ValueError, match="bad.deriv:"):
        dtcheck.verify(bad)
    with pytest.raises(OSError):
        dtcheck.verify(tmp_path / "missing.deriv")


def test_scene_reports_a_recommended_step():
    report = dtcheck.scene(ROOT / "derivation" / "scenes" / "water-droplet-3d.toml")
    assert isinstance(report, dict) and report
    text = str(report)
    assert "dt" in text


def test_a_bad_scene_is_refused(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("this is = = not toml\n")
    with pytest.raises(ValueError, match="bad.toml"):
        dtcheck.scene(bad)
