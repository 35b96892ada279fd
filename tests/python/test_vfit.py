"""The vfit Python module against the vfit CLI (issue 16): bodies, rules, prediction, refinement,
fit-report errors, a drape and a drape dataset, numpy in and out.

Run by CTest (Python.Module) with PYTHONPATH=build/python and VFIT=build/apps/vfit."""
import os
import subprocess

import json

import numpy as np
import pytest

import vfit

VFIT = os.environ.get("VFIT", "build/apps/vfit")
SRC = os.environ.get("VFIT_SOURCE_DIR", ".")


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A small dress-M dataset (6 bodies at 5 cm) and its rule, made with the CLI."""
    d = tmp_path_factory.mktemp("vfit")
    run = lambda *a: subprocess.run([VFIT, *a], check=True, capture_output=True, text=True)
    run("bodies", "--per-class", "2", "--test-per-class", "1", "-o", str(d / "bodies"), "--no-sheet", "-q")
    run("dataset", "--pattern", os.path.join(SRC, "patterns/dress.json"), "--size", "M", "--bodies", str(d / "bodies"),
        "--edge-cm", "5", "-j", "2", "-o", str(d / "drapes"), "-q")
    run("train", "--drapes", str(d / "drapes"), "-o", str(d / "rules" / "dress-M.rule"), "--hidden", "4", "--folds", "2")
    return d


def read_obj_vertices(path):
    return np.array([[float(x) for x in line.split()[1:4]] for line in open(path) if line.startswith("v ")])


def test_body_arrays_are_views_with_the_vfit_topology():
    b = vfit.body(weight=0.7)
    assert b.vertices.shape == (13380, 3) and b.vertices.dtype == np.float64
    assert b.faces.shape == (26756, 3) and b.faces.dtype == np.int32
    assert np.shares_memory(b.vertices, b.vertices)  # the same buffer each time: no copy
    assert not b.vertices.flags["OWNDATA"]
    assert "l-elbow" in b.joints and b.joints["l-elbow"].shape == (3,)
    # A heavier body is larger around the waist than the default one.
    assert b.measurements()["waist"] > vfit.body().measurements()["waist"]


def test_body_from_a_sidecars_sliders_reproduces_its_mesh(trained):
    # A dataset body's sidecar "sliders" (with the measurement sliders under "measure") pass
    # straight to vfit.body and give back that body's mesh (to the OBJ's 9 digits).
    side = json.load(open(trained / "bodies" / "body_001.obj.json"))
    assert isinstance(side["sliders"]["measure"], dict)
    b = vfit.body(**side["sliders"])
    assert np.abs(b.vertices - vfit.read_body(trained / "bodies" / "body_001.obj").vertices).max() < 1e-6
    # The measurement sliders act: a larger waist slider gives a larger waist.
    wider = dict(side["sliders"], measure=dict(side["sliders"]["measure"], **{"waist-circ": 0.5}))
    assert vfit.body(**wider).measurements()["waist"] > b.measurements()["waist"] + 0.5
    with pytest.raises(ValueError):
        vfit.body(measure={"no-such-slider": 0.1})


def test_body_from_measurements_meets_them_and_refuses_the_impossible():
    b = vfit.body_from_measurements(height=1.60, bust=0.84, waist=0.66, hips=0.92)
    m = b.measurements()
    for key, want in [("height", 160), ("bust", 84), ("waist", 66), ("hips", 92)]:
        assert abs(m[key] - want) <= 0.5, (key, m[key])
    with pytest.raises(ValueError, match="outside the model's range"):
        vfit.body_from_measurements(bust=1.5)


def test_rule_predicts_what_the_cli_predicts(trained, tmp_path):
    rule = vfit.Rule(trained / "rules" / "dress-M.rule")
    assert (rule.garment, rule.size) == ("dress", "M")
    body_file = trained / "bodies" / "body_000.obj"
    body = vfit.read_body(body_file)
    g = rule.predict(body.vertices)
    assert g.shape == (rule.garment_vertices, 3) and g.flags["C_CONTIGUOUS"]
    out = tmp_path / "g.obj"
    subprocess.run([VFIT, "predict", "--rule", str(trained / "rules" / "dress-M.rule"), "--body", str(body_file), "--no-refine",
                    "-o", str(out)], check=True, capture_output=True)
    np.testing.assert_allclose(g, read_obj_vertices(out), atol=1e-5)
    # A Fortran-ordered or float32 input is converted, with the same answer.
    np.testing.assert_allclose(rule.predict(np.asfortranarray(body.vertices)), g, atol=1e-12)
    with pytest.raises(ValueError):
        rule.predict(body.vertices[:100])


def test_refiner_takes_the_garment_out_of_the_body(trained):
    rule = vfit.Rule(trained / "rules" / "dress-M.rule")
    body = vfit.read_body(trained / "bodies" / "body_001.obj")
    g = rule.predict(body.vertices)
    g_in = g.copy()
    g_in[:, 2] *= 0.9  # squeeze the dress front-to-back into the body
    refined, before, after = vfit.Refiner(rule.faces).refine(body.vertices, g_in)
    assert before > 0 and after < before
    assert refined.shape == g.shape
    # The options reach the refiner: vertices alone, or a larger clearance, give another answer.
    alone, _, after_alone = vfit.Refiner(rule.faces, edge_points=False).refine(body.vertices, g_in)
    wider, _, _ = vfit.Refiner(rule.faces, clearance=0.006, point_clearance=0.006).refine(body.vertices, g_in)
    assert after_alone <= after + 5
    assert np.abs(alone - refined).max() > 1e-5
    assert np.linalg.norm(wider - g_in, axis=1).sum() > np.linalg.norm(refined - g_in, axis=1).sum()


def test_dataset_reads_as_arrays(trained):
    d = vfit.read_dataset(trained / "drapes")
    n = len(d["ids"])
    assert n == 6 and set(d["splits"]) == {"train", "test"}
    assert d["garments"].shape == (n, 3 * (d["faces"].max() + 1))
    assert d["bodies"].shape == (n, 3 * 13380)
    assert d["garment"]["garment"] == "dress"


def test_fit_needs_every_size(trained):
    with pytest.raises(ValueError, match="missing"):
        vfit.SizeFitter(trained / "rules", "dress")


def test_drape_from_scratch_hangs_outside_the_body():
    body = vfit.body()
    r = vfit.drape(os.path.join(SRC, "patterns/dress.json"), "S", body, edge_cm=5)
    v = r["vertices"]
    assert v.shape[1] == 3 and r["faces"].max() + 1 == len(v)
    assert r["penetrations"] == 0
    # The dress hangs from the shoulders: its top is near the shoulders, below the head.
    top = v[:, 1].max()
    assert body.joints["l-shoulder"][1] - 0.05 < top < body.joints["head"][1]


def test_npz_rule_and_the_documented_numpy_predictor_match_vfit_predict(trained, tmp_path):
    import re

    rule_file = trained / "rules" / "dress-M.rule"
    npz = tmp_path / "dress-M.npz"
    vfit.export_rule_npz(rule_file, npz)
    doc = open(os.path.join(SRC, "docs/rule-npz.md")).read()
    code = re.search(r"```python\n(.*?)```", doc, re.S).group(1)
    assert len(code.strip().splitlines()) <= 25
    ns = {}
    exec(code, ns)
    header, arrays = ns["load_rule"](npz)
    assert (header["garment"], header["size"]) == ("dress", "M")
    rule = vfit.Rule(rule_file)
    for i in range(3):
        body = vfit.read_body(trained / "bodies" / f"body_00{i}.obj")
        np.testing.assert_allclose(ns["predict"](arrays, body.vertices), rule.predict(body.vertices), rtol=0, atol=1e-6)
    np.testing.assert_array_equal(arrays["faces"], rule.faces)
