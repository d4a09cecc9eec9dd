"""examples/notebooks/quickstart.ipynb runs from top to bottom in a fresh
kernel and draws its two figures."""

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")


def test_quickstart_notebook_executes(repo, tmp_path):
    path = repo / "examples" / "notebooks" / "quickstart.ipynb"
    nb = nbformat.read(path, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    # Kept without outputs in the repository.
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in code)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    errors = [o for c in code for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
    images = [o for c in code for o in c.outputs if "image/png" in o.get("data", {})]
    assert len(images) == 2, "expected the Delta(T) plot and the outcome map"
    # The Fig. 4 stop printed by the notebook is the singularity of Eq. (crit).
    stop_text = "".join(
        o.get("data", {}).get("text/plain", "") for o in code[1].outputs
    )
    assert "singularity" in stop_text and "crash" in stop_text
    # The sweep found both sides of the transition (Eq. (tresh)).
    counts = "".join(o.get("data", {}).get("text/plain", "") for o in code[-1].outputs)
    assert "singular_crash" in counts and "sliding" in counts, counts
