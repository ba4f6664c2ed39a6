#!/usr/bin/env python3
"""Impact-point sweeps of the LaminatedGlass FMU on Dask distributed.

Every combination of impact point, speed and angle is one task: it writes the scene (the preset
or scene file with the impactor moved, its velocity set and the run's overrides) next to the FMU
on the worker, runs one FMU instance with `threads = 1` to the scene's duration through fmpy and
returns the FMU's own outputs: `hic15` and its window, the crack onset, the broken bonds, the peak
contact force and acceleration. Results go to a CSV and a HIC15 map of the plate (PNG, one panel
per speed and angle, coloured in Euro NCAP's head-impact bands).

    python examples/sweep.py                          # a LocalCluster, one worker per core
    python examples/sweep.py --workers 2 --grid 3x2 --duration 2e-3 --out target/sweep
    python examples/sweep.py --scheduler tcp://10.0.0.5:8786 --grid 20x10   # a running cluster

On a cluster the FMU and the scene travel with the tasks (the FMU's bytes are scattered to every
worker once), so the workers need only Python with fmpy and tomli-w (`pip install "fmpy==0.3.*"
tomli-w "dask[distributed]"`), no shared file system. Start one with `dask scheduler` on one
machine and `dask worker tcp://SCHEDULER:8786 --nthreads 1 --nworkers N` on each of the others
(N = its cores: each task is one single-threaded instance).
"""

import argparse
import csv
import hashlib
import math
import os
import socket
import sys
import tempfile
import time
import tomllib
import zipfile

import tomli_w

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_FMU = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "fmu", "LaminatedGlass.fmu")
# Euro NCAP's head-impact bands of HIC15 (pedestrian protection protocol): green, yellow, orange,
# brown, red
BANDS = [(650.0, "#2ca02c"), (1000.0, "#ffdd00"), (1350.0, "#ff8c00"), (1700.0, "#8b4513"), (math.inf, "#d62728")]
OUTPUTS = ["hic15", "hic_t1", "hic_t2", "crack_time", "broken_bonds", "contact_force", "impactor_acceleration"]
G = 9.80665


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--fmu", default=DEFAULT_FMU, help="the FMU (default: %(default)s)")
    p.add_argument("--scene", default="windshield_headform",
                   help="a preset packaged in the FMU's resources/ or a scene file (.toml) (default: %(default)s)")
    p.add_argument("--grid", default="5x3",
                   help="NXxNZ impact points evenly over the plate inset by --margin (default: %(default)s)")
    p.add_argument("--points", help="explicit impact points 'x,z;x,z;...' in m (instead of --grid)")
    p.add_argument("--margin", type=float, default=0.1, help="inset of the grid from the plate's edges, m (default: %(default)s)")
    p.add_argument("--speeds", default="11.1", help="impact speeds, m/s, comma-separated (default: %(default)s)")
    p.add_argument("--angles", default="0",
                   help="angles of the impact velocity from the plate's normal, degrees, comma-separated; "
                        "the tangential part along +x (default: %(default)s)")
    p.add_argument("--duration", type=float, help="simulated time per point, s (default: the scene's)")
    p.add_argument("--output-interval", type=float, default=1e-4,
                   help="communication step, s (the HIC is computed inside the FMU at every internal step; default: %(default)s)")
    p.add_argument("--de-radius", type=float, help="FMU parameter de_radius, m (default: the scene's)")
    p.add_argument("--fine-size", type=float, help="the scene's fe_mesh.fine_size, m (default: the scene's)")
    p.add_argument("--de-zone", help="FMU parameter de_zone: scene, none, whole, auto (default: the scene's)")
    p.add_argument("--no-fracture", action="store_true", help="FMU parameter fracture = false")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=os.cpu_count(), help="LocalCluster workers (default: the cores, %(default)s)")
    p.add_argument("--out", default=os.path.join(ROOT, "target", "sweep"), help="output directory (default: %(default)s)")
    return p.parse_args(argv)


def scene_text(fmu, scene):
    """The scene file's text: a preset from the FMU's resources/, or a file."""
    if os.path.exists(scene):
        return open(scene).read()
    with zipfile.ZipFile(fmu) as z:
        try:
            return z.read(f"resources/{scene}.toml").decode()
        except KeyError:
            sys.exit(f"no scene file '{scene}' and no preset resources/{scene}.toml in {fmu}")


def points(args, scene):
    if args.points:
        return [tuple(float(v) for v in p.split(",")) for p in args.points.split(";") if p.strip()]
    nx, nz = (int(v) for v in args.grid.lower().split("x"))
    length, width = scene["length"], scene["width"]

    def axis(n, size):
        lo, hi = args.margin, size - args.margin
        return [0.5 * size] if n == 1 else [lo + (hi - lo) * i / (n - 1) for i in range(n)]

    return [(x, z) for z in axis(nz, width) for x in axis(nx, length)]


def point_scene(scene, x, z, speed, angle_deg, args):
    """The scene of one task: the impactor over (x, z), touching, at `speed` and `angle_deg`."""
    s = dict(scene)
    imp = dict(s["impactor"])
    a = math.radians(angle_deg)
    imp["center_x"], imp["center_z"] = x, z
    imp["initial_velocity"] = -speed * math.cos(a)
    imp["initial_tangential_velocity"] = [speed * math.sin(a), 0.0]
    s["impactor"] = imp
    s["name"] = f"{scene.get('name', 'scene')}_x{x:.4f}_z{z:.4f}_v{speed:g}_a{angle_deg:g}"
    # the probes follow the impact point (deflection under the head); a scene file without them
    # has them there already (their default: the bottom surface under the impact point)
    for probe in ("probe", "stress_probe"):
        if probe in s:
            s[probe] = [x, s[probe][1], z]
    if args.duration:
        s["duration"] = args.duration
    if args.fine_size:
        s["fe_mesh"] = dict(s["fe_mesh"], fine_size=args.fine_size)
    return s


# a scene file's duration when it gives none, s (Scene::DEFAULT_DURATION, src/scene/presets.rs)
DEFAULT_DURATION = 1e-3

_FMU_CACHE = {}


def local_fmu(fmu_bytes):
    """The FMU unpacked once per worker process (keyed by its hash)."""
    from fmpy import extract

    key = hashlib.sha256(fmu_bytes).hexdigest()[:16]
    if key not in _FMU_CACHE:
        directory = os.path.join(tempfile.gettempdir(), f"laminated_glass_sweep_{key}_{os.getpid()}")
        os.makedirs(directory, exist_ok=True)
        path = os.path.join(directory, "LaminatedGlass.fmu")
        with open(path, "wb") as f:
            f.write(fmu_bytes)
        _FMU_CACHE[key] = (directory, extract(path, unzipdir=os.path.join(directory, "unpacked")))
    return _FMU_CACHE[key]


def run_point(fmu_bytes, scene, start_values, output_interval):
    """One task: the FMU run to the scene's duration; the FMU's own outputs at its end."""
    from fmpy import simulate_fmu

    directory, unzipdir = local_fmu(fmu_bytes)
    path = os.path.join(directory, scene["name"] + ".toml")
    with open(path, "wb") as f:
        f.write(tomli_w.dumps(scene).encode())
    t0 = time.perf_counter()
    r = simulate_fmu(unzipdir, start_values={"scene": path, "threads": 1, **start_values},
                     stop_time=scene.get("duration", DEFAULT_DURATION), output_interval=output_interval, output=OUTPUTS)
    wall = time.perf_counter() - t0
    os.remove(path)
    imp = scene["impactor"]
    return {
        "x_m": imp["center_x"],
        "z_m": imp["center_z"],
        "speed_m_s": math.hypot(imp["initial_velocity"], imp["initial_tangential_velocity"][0]),
        "angle_deg": math.degrees(math.atan2(imp["initial_tangential_velocity"][0], -imp["initial_velocity"])),
        "hic15": float(r["hic15"][-1]),
        "hic_t1_s": float(r["hic_t1"][-1]),
        "hic_t2_s": float(r["hic_t2"][-1]),
        "crack_time_s": float(r["crack_time"][-1]),
        "broken_bonds": int(r["broken_bonds"][-1]),
        "peak_contact_force_N": float(max(abs(r["contact_force"]))),
        "peak_acceleration_g": float(max(abs(r["impactor_acceleration"])) / G),
        "duration_s": scene.get("duration", DEFAULT_DURATION),
        "wall_s": wall,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
    }


def tasks(args):
    """The scene of every task, and the FMU parameters all tasks share."""
    scene = tomllib.loads(scene_text(args.fmu, args.scene))
    speeds = [float(v) for v in args.speeds.split(",")]
    angles = [float(v) for v in args.angles.split(",")]
    scenes = [point_scene(scene, x, z, v, a, args) for v in speeds for a in angles for (x, z) in points(args, scene)]
    start = {}
    if args.de_radius:
        start["de_radius"] = args.de_radius
    if args.de_zone:
        start["de_zone"] = args.de_zone
    if args.no_fracture:
        start["fracture"] = False
    return scene, scenes, start


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def plot_map(rows, scene, path):
    """HIC15 over the plate, one panel per (speed, angle), in Euro NCAP's bands."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Rectangle

    cases = sorted({(r["speed_m_s"], r["angle_deg"]) for r in rows})
    fig, axes = plt.subplots(1, len(cases), figsize=(6.5 * len(cases), 4.6), squeeze=False)
    cmap = ListedColormap([c for _, c in BANDS])
    # the last band drawn to 2400 (values beyond take its colour)
    norm = BoundaryNorm([0.0] + [b for b, _ in BANDS[:-1]] + [2400.0], cmap.N, clip=True)
    for ax, (speed, angle) in zip(axes[0], cases):
        sel = [r for r in rows if (r["speed_m_s"], r["angle_deg"]) == (speed, angle)]
        ax.add_patch(Rectangle((0, 0), scene["length"], scene["width"], fill=False, lw=1.5))
        sc = ax.scatter([r["x_m"] for r in sel], [r["z_m"] for r in sel], c=[r["hic15"] for r in sel],
                        cmap=cmap, norm=norm, s=900, marker="s", edgecolors="k")
        for r in sel:
            ax.annotate(f"{r['hic15']:.0f}", (r["x_m"], r["z_m"]), ha="center", va="center", fontsize=8)
        ax.set_xlim(-0.02 * scene["length"], 1.02 * scene["length"])
        ax.set_ylim(-0.02 * scene["width"], 1.02 * scene["width"])
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_title(f"HIC15, {speed:g} m/s at {angle:g} deg, {sel[0]['duration_s'] * 1e3:g} ms")
    cb = fig.colorbar(sc, ax=axes[0].tolist(), ticks=[325, 825, 1175, 1525, 2050])
    cb.ax.set_yticklabels(["< 650", "650-1000", "1000-1350", "1350-1700", ">= 1700"])
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv=None):
    args = parse_args(argv)
    from dask.distributed import Client, LocalCluster, as_completed

    if not os.path.exists(args.fmu):
        sys.exit(f"no FMU at {args.fmu}: build it first (cargo run --release -p fmu-build -- --simulate)")
    scene, scenes, start = tasks(args)
    fmu_bytes = open(args.fmu, "rb").read()
    if __name__ != "__main__":
        # imported (a test, a notebook): the workers cannot import this file, so its functions
        # travel by value
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    cluster = None if args.scheduler else LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True)
    client = Client(args.scheduler or cluster)
    print(f"{len(scenes)} points on {len(client.scheduler_info()['workers'])} workers ({client.dashboard_link})", flush=True)
    t0 = time.perf_counter()
    try:
        fmu_future = client.scatter(fmu_bytes, broadcast=True)
        futures = [client.submit(run_point, fmu_future, s, start, args.output_interval, pure=False) for s in scenes]
        rows = []
        for done, row in as_completed(futures, with_results=True):
            rows.append(row)
            print(f"[{len(rows)}/{len(scenes)}] x = {row['x_m']:.3f} m, z = {row['z_m']:.3f} m, {row['speed_m_s']:g} m/s "
                  f"at {row['angle_deg']:g} deg: HIC15 {row['hic15']:.1f}, crack at {row['crack_time_s']:.3e} s, "
                  f"{row['wall_s']:.1f} s on {row['worker']}", flush=True)
    finally:
        client.close()
        if cluster:
            cluster.close()
    wall = time.perf_counter() - t0
    rows.sort(key=lambda r: (r["speed_m_s"], r["angle_deg"], r["z_m"], r["x_m"]))
    os.makedirs(args.out, exist_ok=True)
    csv_path, png_path = os.path.join(args.out, "sweep.csv"), os.path.join(args.out, "hic15_map.png")
    write_csv(rows, csv_path)
    plot_map(rows, scene, png_path)
    busy = sum(r["wall_s"] for r in rows)
    print(f"{len(rows)} points in {wall:.1f} s wall ({busy:.1f} s in the FMU runs); wrote {csv_path} and {png_path}")
    return rows


if __name__ == "__main__":
    main()
