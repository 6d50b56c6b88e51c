"""Every course notebook (docs/course/*.ipynb) executes top to bottom without an error."""
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat", reason="the notebook tests need nbformat/nbclient (docs extra)")
nbclient = pytest.importorskip("nbclient", reason="the notebook tests need nbclient (docs extra)")
pytest.importorskip("ipykernel", reason="the notebook tests need ipykernel (docs extra)")

COURSE = Path(__file__).resolve().parents[1] / "docs" / "course"
NOTEBOOKS = sorted(COURSE.glob("*.ipynb"))


def test_one_notebook_per_chapter():
    assert [p.name[:2] for p in NOTEBOOKS] == [f"{k:02d}" for k in range(1, 11)]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs(path, tmp_path):
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=180, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
    # each chapter teaches its terms in English and Japanese (JIS B 0134)
    text = "".join(c.source for c in nb.cells if c.cell_type == "markdown")
    assert "日本語" in text and "English" in text
