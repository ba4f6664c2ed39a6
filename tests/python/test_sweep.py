"""examples/sweep.py: impact points on Dask distributed (a LocalCluster of two workers), one FMU
instance with threads = 1 per task."""

import csv
import os
import sys
import tomllib
import zipfile

import tomli_w

from test_fmu import FMU, ROOT

sys.path.insert(0, os.path.join(ROOT, "examples"))
import sweep  # noqa: E402


def small_plate(tmp_path):
    """The windshield preset cut to a 300 x 200 mm plate with an 8.4 mm fine size, 1 ms."""
    with zipfile.ZipFile(FMU) as z:
        s = tomllib.loads(z.read("resources/windshield_headform.toml").decode())
    s["name"] = "small_plate"
    s["length"], s["width"] = 0.3, 0.2
    s["fe_mesh"]["fine_size"] = 8.4e-3
    # the FE glass unbreakable: its drawn strengths would break the mirror symmetry checked below
    s["fracture"]["fe_glass"] = False
    s["duration"] = 1e-3
    path = tmp_path / "small_plate.toml"
    path.write_text(tomli_w.dumps(s))
    return path


def test_four_coarse_points_on_two_local_workers(tmp_path):
    """Four points (a 2 x 2 grid, FE-only glass: no DE zone, no fracture) on two local workers:
    the CSV and the map are written, every HIC15 is positive and finite, and the plate's mirror
    symmetry holds: the four points are mirror images about the plate's centre lines, and the
    bead-supported plate and its graded mesh are symmetric, so the four HIC15 agree to round-off
    (measured 5e-13; bound 1e-9). A task's result is the FMU's: the same point run here, in this
    process, gives the same HIC15 bit for bit (threads = 1 and the model are deterministic)."""
    scene = small_plate(tmp_path)
    out = tmp_path / "out"
    rows = sweep.main(["--fmu", FMU, "--scene", str(scene), "--workers", "2", "--grid", "2x2", "--margin", "0.08",
                       "--de-zone", "none", "--no-fracture", "--out", str(out)])
    assert len(rows) == 4
    with open(out / "sweep.csv") as f:
        table = list(csv.DictReader(f))
    assert len(table) == 4 and {"x_m", "z_m", "hic15", "hic_t1_s", "hic_t2_s", "wall_s"} <= set(table[0])
    assert os.path.getsize(out / "hic15_map.png") > 10_000
    hics = [r["hic15"] for r in rows]
    print(f"HIC15 at the four points: {hics}; workers {sorted({r['worker'] for r in rows})}")
    assert all(0 < h < 1e5 for h in hics), hics
    assert max(hics) - min(hics) <= 1e-9 * max(hics), hics
    args = sweep.parse_args(["--fmu", FMU, "--scene", str(scene), "--grid", "2x2", "--margin", "0.08",
                             "--de-zone", "none", "--no-fracture"])
    _, scenes, start = sweep.tasks(args)
    here = sweep.run_point(open(FMU, "rb").read(), scenes[0], start, args.output_interval)
    first = next(r for r in rows if (r["x_m"], r["z_m"]) == (here["x_m"], here["z_m"]))
    assert here["hic15"] == first["hic15"], (here, first)
