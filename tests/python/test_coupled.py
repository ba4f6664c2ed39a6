"""examples/coupled_headform.py: the glass FMU in motion mode coupled by an fmpy master to the
partner headform FMU (examples/headform/headform.py, built here with pythonfmu)."""

import os
import subprocess
import sys
import tomllib
import zipfile

import pytest
import tomli_w

from test_fmu import FMU, ROOT

sys.path.insert(0, os.path.join(ROOT, "examples"))
import coupled_headform  # noqa: E402

HEADFORM_PY = os.path.join(ROOT, "examples", "headform", "headform.py")


@pytest.fixture(scope="module")
def headform_fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("headform")
    subprocess.run([os.path.join(os.path.dirname(sys.executable), "pythonfmu"), "build", "-f", HEADFORM_PY, "-d", str(out)],
                   check=True, cwd=out, capture_output=True)
    return str(out / "Headform.fmu")


def fe_plate(tmp_path):
    """The windshield preset cut to a 300 x 200 mm plate, 8.4 mm fine size, FE-only glass, struck by
    the rigid sphere (the preset's headform without its skin: the partner headform brings its own)."""
    with zipfile.ZipFile(FMU) as z:
        s = tomllib.loads(z.read("resources/windshield_headform.toml").decode())
    s.update(name="fe_plate", length=0.3, width=0.2, de_zone="none", probe=[0.15, s["probe"][1], 0.1],
             stress_probe=[0.15, 0.0, 0.1])
    s["fe_mesh"]["fine_size"] = 8.4e-3
    s["fracture"]["enabled"] = False
    s["fracture"]["fe_glass"] = False
    s["impactor"]["center_x"] = 0.15
    s["impactor"]["skin_thickness"] = 0.0
    path = tmp_path / "fe_plate.toml"
    path.write_text(tomli_w.dumps(s))
    return str(path)


def test_certified_skin_closed_form():
    """The skin law's calibration: a 4.5 kg headform dropped from 376 mm on F = k d^n stops at
    d_max with m g h = k d_max^(n + 1) / (n + 1) and peaks at k d_max^n = m 250 g (to 1e-12)."""
    sys.path.insert(0, os.path.dirname(HEADFORM_PY))
    pytest.importorskip("pythonfmu")
    import headform

    for n in (1.0, 1.5, 2.0):
        k = headform.certified_skin_stiffness(4.5, n)
        energy, peak = 4.5 * headform.G * 0.376, 4.5 * 250 * headform.G
        d = (energy * (n + 1) / k) ** (1 / (n + 1))
        assert abs(k * d**n / peak - 1) < 1e-12, (n, k, d)
    print(f"n = 1.5: k = {headform.certified_skin_stiffness(4.5, 1.5):.4e} N/m^1.5")


@pytest.fixture(scope="module")
def runs(headform_fmu, tmp_path_factory):
    """On the FE plate over 6 ms, through the fmpy master: the glass FMU's free mode (its rigid
    sphere inside) at h = 1e-5 s, the rigid skin's motion-mode coupling at h = 2e-5 and 1e-5 s, and
    the certified skin's force-mode coupling at 2e-5, 1e-5 and 5e-6 s."""
    tmp = tmp_path_factory.mktemp("coupled")
    scene = fe_plate(tmp)
    skin = coupled_headform.skin_scene(FMU, scene, str(tmp))
    return {
        "scene": scene,
        "free": coupled_headform.free_mode(FMU, scene, 6e-3, 1e-5),
        "rigid": {h: coupled_headform.coupled(FMU, headform_fmu, scene, 6e-3, h, rigid_skin=True) for h in (2e-5, 1e-5)},
        "skin": {h: coupled_headform.coupled_skin(FMU, headform_fmu, skin, 6e-3, h) for h in (2e-5, 1e-5, 5e-6)},
        "skin_scene": skin,
    }


def test_rigid_headform_coupling_converges_to_free_mode_at_first_order(runs):
    """With a rigid skin the coupled pair is the glass FMU's free mode (its rigid sphere
    integrated inside): the coupled HIC15 tends to the free mode's as h -> 0 at first order, the
    master holding the glass's mean force over each step. Measured on this plate over 6 ms: the
    error halves with h (ratio 2.0: bound [1.6, 2.4], first order and not worse) and is 0.6% at
    h = 10 us (bound 1%)."""
    ref = runs["free"]
    errs = [runs["rigid"][h]["hic15"] / ref["hic15"] - 1 for h in (2e-5, 1e-5)]
    print(f"rigid: coupled HIC15 errors {errs} at h = 2e-5, 1e-5 s against free mode {ref['hic15']:.2f}")
    assert abs(errs[1]) < 1e-2, errs
    assert 1.6 <= errs[0] / errs[1] <= 2.4, errs


def test_certified_skin_in_force_mode_converges_and_softens_the_blow(runs):
    """The certified skin, the pair in force mode (a compliant skin in motion mode is an algebraic
    loop the explicit coupling cannot carry): no closed form stands behind it, so it must converge
    to itself, the change between halvings of h halving (first order: ratio in [1.6, 2.4]; it
    measured 1.94 between 2e-5, 1e-5 and 5e-6 s), and the skin in series with the glass must lower
    HIC15 below the rigid sphere's free mode (it measured 17457 against 20732 at h = 1e-5 s, -16%;
    the bound asks only for a drop of 5%, the skin's softening and not the coupling's error, which
    is 0.2%)."""
    ref = runs["free"]
    hic = [runs["skin"][h]["hic15"] for h in (2e-5, 1e-5, 5e-6)]
    changes = [hic[1] - hic[0], hic[2] - hic[1]]
    print(f"skin: HIC15 {hic} at h = 2e-5, 1e-5, 5e-6 s; free mode (rigid) {ref['hic15']:.2f}")
    assert 1.6 <= changes[0] / changes[1] <= 2.4, hic
    assert hic[1] < 0.95 * ref["hic15"], (hic, ref)


def test_fmucontainer_of_the_pair_runs_in_fmpy_as_the_master_does(headform_fmu, runs, tmp_path):
    """The pair packaged by fmu-manipulation-toolbox's fmucontainer (sequential: headform, then
    glass) and simulated by fmpy's simulate_fmu at h = 1e-5 s gives the fmpy master's HIC15 and
    window: the same Gauss-Seidel coupling, done by code no one here wrote (1e-12: the same
    floating-point operations in the same order; it measured equal to the last bit)."""
    from fmpy import simulate_fmu

    fmu = coupled_headform.container(FMU, headform_fmu, runs["skin_scene"], 1e-5, str(tmp_path))
    r = simulate_fmu(fmu, stop_time=6e-3, output_interval=1e-5, output=["hic15", "hic_t1", "hic_t2", "skin_force"])
    last, want = r[-1], runs["skin"][1e-5]
    print(f"container: HIC15 {last['hic15']:.6f} over [{last['hic_t1'] * 1e3:.3f}, {last['hic_t2'] * 1e3:.3f}] ms; "
          f"master {want['hic15']:.6f}; peak skin force {-r['skin_force'].min():.0f} N")
    assert abs(last["hic15"] / want["hic15"] - 1) < 1e-12, (last, want)
    assert abs(last["hic_t1"] - want["hic_t1"]) < 1e-12 and abs(last["hic_t2"] - want["hic_t2"]) < 1e-12
    assert abs(-r["skin_force"].min() / want["peak_force"] - 1) < 1e-12


def test_rust_master_through_rust_fmi_agrees_with_the_fmpy_master(headform_fmu, runs, tmp_path):
    """examples/rust-master drives both FMUs through rust-fmi's importer (the fmi crate, bindgen
    bindings over the FMI headers, a PythonFMU headform in a Rust process): its free mode, rigid
    and skin couplings at h = 2e-5 and 1e-5 s must give the fmpy master's HIC15, window, peak force
    and skin compression (1e-12: the same calls in the same order on the same FMUs; it measured
    equal to the last bit). So the first-order convergence to free mode and the skin's figures
    above hold for the Rust master too."""
    import csv

    # in the test profile, by the build tests/run.sh made of the whole workspace (the same command:
    # nothing to do after it; `-p headform-master` alone would resolve other features and build
    # its dependencies again): the master's speed is the FMUs'
    subprocess.run(["cargo", "build", "--profile", "test", "-q", "--workspace", "--bins", "--tests", "--examples"],
                   cwd=ROOT, check=True)
    exe = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "debug", "headform-master")
    out = tmp_path / "rust_master.csv"
    subprocess.run([exe, "--glass", FMU, "--headform", headform_fmu, "--scene", runs["scene"], "--duration", "6e-3",
                    "--steps", "2e-5,1e-5", "--python", sys.executable, "--csv", str(out)], check=True)
    rows = list(csv.DictReader(open(out)))
    assert [(r["coupling"], float(r["h"])) for r in rows] == [
        ("free", 1e-5), ("rigid", 2e-5), ("rigid", 1e-5), ("skin", 2e-5), ("skin", 1e-5)]
    for r in rows:
        want = runs["free"] if r["coupling"] == "free" else runs[r["coupling"]][float(r["h"])]
        for key in ("hic15", "hic_t1", "hic_t2", "peak_force") + (() if r["coupling"] == "free" else ("max_skin_compression",)):
            got = float(r[key])
            assert abs(got - want[key]) <= 1e-12 * max(1.0, abs(want[key])), (r, key, got, want[key])
        print(f"rust master {r['coupling']} h = {r['h']}: HIC15 {float(r['hic15']):.6f} = fmpy {want['hic15']:.6f}")
