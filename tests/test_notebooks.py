"""Both notebooks execute, at small size, on a run file and a sweep made here."""

import os
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

import sonarsim

pytestmark = pytest.mark.slow

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def execute(name, env, workdir):
    notebook = nbformat.read(NOTEBOOKS / name, as_version=4)
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)  # the kernel inherits the environment
    try:
        NotebookClient(
            notebook,
            timeout=300,
            kernel_name="python3",
            resources={"metadata": {"path": str(workdir)}},
        ).execute()
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
    return notebook


def outputs_text(notebook):
    return "\n".join(
        output.get("text", "")
        for cell in notebook.cells
        if cell.cell_type == "code"
        for output in cell.get("outputs", [])
    )


def test_paper_figures_notebook(tmp_path, small_scenario):
    path = sonarsim.write_run(tmp_path / "mission.h5", sonarsim.run_mission(small_scenario))
    notebook = execute("paper_figures.ipynb", {"SONARSIM_RUN": str(path)}, tmp_path)
    text = outputs_text(notebook)
    assert "small, seed 0" in text and "min P / C*" in text


def test_sweep_analysis_notebook(tmp_path):
    from sonarsim.sweep import run_sweep

    spec = tmp_path / "spec.toml"
    spec.write_text(
        'seeds = [0, 1]\n[grid]\n"fleet.n_vehicles" = [1, 2]\n[set]\n'
        '"seabed.n_points" = 201\n"simulation.duration" = 5.0\n'
        '"simulation.time_step" = 0.05\n'
    )
    index = run_sweep(spec, tmp_path / "sweep", n_workers=1, progress=False)
    notebook = execute("sweep_analysis.ipynb", {"SONARSIM_SWEEP": str(index)}, tmp_path)
    assert "4 runs; swept: ['fleet.n_vehicles']" in outputs_text(notebook)
