"""Pictures, checkpoints and GSD trajectories: what the module writes is what
the command line writes, and what it reads is checked."""

import numpy as np
import pytest
from PIL import Image

import granular_gas as gg


def test_a_snapshot_array_is_the_png_the_command_line_writes(cli, tmp_path):
    for color in ("uniform", "speed", "order"):
        png = tmp_path / f"cli-{color}.png"
        cli_color = "structure" if color == "order" else color
        cli("snapshot", "--preset", "fig3", "--n", 300, "--seed", 3, "--t-end", 0.5,
            "--size", 256, "--color", cli_color, "--out", png)
        sim = gg.Simulation(preset="fig3", n=300, seed=3)
        sim.advance(0.5)
        img = sim.snapshot(color=color, size=256, path=tmp_path / f"py-{color}.png")
        assert img.shape == (256, 256, 3) and img.dtype == np.uint8
        want = np.asarray(Image.open(png).convert("RGB"))
        assert np.array_equal(img, want), color
        assert (tmp_path / f"py-{color}.png").read_bytes() == png.read_bytes()
        # a picture of disks: dark disks on a light box, about nu of it
        if color == "uniform":
            dark = (img.mean(axis=2) < 128).mean()
            assert 0.2 < dark < 0.5, dark
    sim = gg.Simulation(preset="fig3", n=100)
    with pytest.raises(ValueError, match="sepia"):
        sim.snapshot(color="sepia")
    with pytest.raises(ValueError, match="8"):
        sim.snapshot(size=8)
    with pytest.raises(OSError):
        sim.snapshot(path=tmp_path / "no-such-folder" / "x.png")


def test_save_and_load_continue_bit_for_bit(tmp_path):
    sim = gg.Simulation(preset="fig3", seed=8, n=200)
    sim.advance(0.4)
    sim.set(r=0.8)
    sim.save(tmp_path / "gas.ckpt")
    again = gg.Simulation.load(tmp_path / "gas.ckpt")
    assert again.params == sim.params and again.time == sim.time
    sim.advance(0.6)
    again.advance(0.6)
    assert np.array_equal(sim.positions, again.positions)
    assert np.array_equal(sim.velocities, again.velocities)
    assert sim.collisions == again.collisions


def test_a_run_checkpoint_loads_and_damaged_files_are_refused(cli, tmp_path):
    ckpt = tmp_path / "run.ckpt"
    cli("run", "--preset", "fig3", "--n", 100, "--t-end", 1.0, "--checkpoint", ckpt,
        "--checkpoint-every", 0.5)
    sim = gg.Simulation.load(ckpt)
    assert sim.n == 100 and sim.time == 1.0
    sim.advance(0.1)
    data = bytearray(ckpt.read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / "bad.ckpt").write_bytes(bytes(data))
    with pytest.raises(ValueError, match="corrupted"):
        gg.Simulation.load(tmp_path / "bad.ckpt")
    (tmp_path / "text.ckpt").write_text("hello")
    with pytest.raises(ValueError, match="not a granular-gas checkpoint"):
        gg.Simulation.load(tmp_path / "text.ckpt")
    with pytest.raises(FileNotFoundError):
        gg.Simulation.load(tmp_path / "missing.ckpt")


def test_a_gsd_trajectory_reads_back_with_the_gsd_package(tmp_path):
    import gsd.hoomd

    sim = gg.Simulation(preset="fig3", seed=3, n=300)
    sim.advance(0.5)
    t0 = sim.time
    path = tmp_path / "t.gsd"
    frames = sim.write_gsd(path, every=0.1, t_end=t0 + 0.3)
    assert frames == 4 and sim.time == t0 + 0.3
    assert not (tmp_path / "t.gsd.part").exists()
    L = sim.box["Lx"]
    with gsd.hoomd.open(path) as f:
        assert len(f) == 4
        times = [float(frame.log["time"][0]) for frame in f]
        assert np.allclose(times, [t0, t0 + 0.1, t0 + 0.2, t0 + 0.3], rtol=0, atol=1e-12)
        last = f[-1]
        assert last.configuration.dimensions == 2
        assert np.allclose(last.configuration.box, [L, L, 0, 0, 0, 0])
        assert last.particles.N == 300
        assert list(last.particles.types) == ["A"]
        assert np.all(last.particles.typeid == 0)
        assert np.allclose(last.particles.diameter, sim.diameter)
        pos = last.particles.position
        assert pos.shape == (300, 3) and np.all(pos[:, 2] == 0)
        # HOOMD's box is centred on the origin
        assert np.all(pos[:, :2] >= -L / 2) and np.all(pos[:, :2] < L / 2)
        want = sim.positions - L / 2
        assert np.allclose(pos[:, :2], want.astype(np.float32), atol=1e-6 * L)
        assert np.allclose(last.particles.velocity[:, :2], sim.velocities, rtol=1e-6)
        assert int(last.configuration.step) == sim.collisions
        assert np.isclose(float(last.log["temperature"][0]), sim.temperature, rtol=1e-12)
    with pytest.raises(ValueError, match="every"):
        sim.write_gsd(tmp_path / "u.gsd", every=0.0, t_end=sim.time + 1)
    assert not (tmp_path / "u.gsd").exists()


def test_a_gsd_trajectory_reads_in_ovito(tmp_path):
    # OVITO's own GSD reader: frames, a 2D cell of side L, positions in its
    # (centred) cell, radii, velocities.
    from ovito.io import import_file

    sim = gg.Simulation(preset="fig3", seed=3, n=300)
    sim.advance(0.5)
    path = tmp_path / "t.gsd"
    sim.write_gsd(path, every=0.1, t_end=sim.time + 0.3)
    pipeline = import_file(str(path))
    assert pipeline.source.num_frames == 4
    data = pipeline.compute(3)
    L = sim.box["Lx"]
    assert data.particles.count == 300 and data.cell.is2D
    assert np.allclose(np.diag(np.asarray(data.cell)[:2, :2]), [L, L], rtol=1e-6)
    pos = np.asarray(data.particles.positions)
    assert np.allclose(pos[:, :2], sim.positions - L / 2, atol=1e-6 * L)
    assert np.allclose(np.asarray(data.particles["Radius"]), sim.diameter / 2, rtol=1e-6)
    assert np.allclose(np.asarray(data.particles.velocities)[:, :2], sim.velocities, rtol=1e-5,
                       atol=1e-7)
