"""Execute examples/walkthrough.ipynb end to end (outputs are not stored in the repository)."""
import os

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install 'wheelset[test]')")
nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install 'wheelset[test]')")
pytest.importorskip("ipykernel", reason="ipykernel is not installed: no 'python3' kernel to run the notebook")
pytest.importorskip("matplotlib", reason="the notebook draws figures: matplotlib is not installed")

NOTEBOOK = os.path.join(os.path.dirname(__file__), os.pardir, "examples", "walkthrough.ipynb")


def test_notebook_has_no_stored_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.get("outputs") and cell.get("execution_count") is None


def test_walkthrough_runs(tmp_path, monkeypatch):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("WHEELSET_EXAMPLES", os.path.dirname(NOTEBOOK))
    client = nbclient.NotebookClient(nb, timeout=120, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    text = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                     for o in c.get("outputs", []) if o.get("output_type") == "stream")
    assert "verdict: FAIL" in text          # the poor integrator is caught
    assert "verdict: PASS" in text          # the exact reference passes
    images = sum(1 for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
                 if "image/png" in o.get("data", {}))
    assert images >= 6
