"""A run from Python writes the same bytes as `oba run`."""

import subprocess

import pytest

import oba
from conftest import SCENES


@pytest.mark.parametrize("name, frames", [("stack", 15), ("pendulum", 20)])
def test_python_run_equals_cli_run_bit_for_bit(tmp_path, oba_exe, name, frames):
    scene = SCENES / f"{name}.json"
    cli, py = tmp_path / "cli", tmp_path / "py"
    subprocess.run([oba_exe, "run", str(scene), "-q", "--contacts", "--frames", str(frames), "--out", str(cli)],
                   check=True)
    sim = oba.run(scene, frames=frames, out=py, contacts=True)
    assert sorted(sim.files) == ["animation.glb", "contacts.csv", "stats.csv", "trajectory.csv"]
    for f in ["trajectory.csv", "contacts.csv", "animation.glb"]:
        assert (cli / f).read_bytes() == (py / f).read_bytes(), f
    # stats.csv: the same but for the wall-clock columns.
    a, b = [(d / "stats.csv").read_text().splitlines() for d in (cli, py)]
    header = a[0].split(",")
    assert len(a) == len(b) == frames + 1 and b[0] == a[0]
    kept = [i for i, c in enumerate(header) if not c.endswith("seconds")]
    for ra, rb in zip(a[1:], b[1:]):
        assert [ra.split(",")[i] for i in kept] == [rb.split(",")[i] for i in kept]


def test_outputs_without_contacts_remove_a_stale_file(tmp_path):
    oba.run(SCENES / "stack.json", frames=2, out=tmp_path, contacts=True)
    assert (tmp_path / "contacts.csv").exists()
    with oba.Simulation(oba.Scene.load(SCENES / "stack.json"), out=tmp_path) as sim:
        sim.step(2)
    assert not (tmp_path / "contacts.csv").exists()
    assert (tmp_path / "animation.glb").stat().st_size > 0
    with pytest.raises(oba.OutputError, match="closed"):
        sim.step()


def test_an_unwritable_output_folder_is_an_output_error(tmp_path):
    (tmp_path / "file").write_text("")
    with pytest.raises(oba.OutputError, match="file/out"):
        oba.Simulation(oba.Scene.load(SCENES / "stack.json"), out=tmp_path / "file" / "out")
