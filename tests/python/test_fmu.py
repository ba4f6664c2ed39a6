"""The packaged FMU (target/fmu/LaminatedGlass.fmu, written by fmu-build) in fmpy."""

import math
import os

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "fmu", "LaminatedGlass.fmu")
H = 1e-5


@pytest.fixture(scope="module")
def md():
    return read_model_description(FMU)


@pytest.fixture(scope="module")
def unzipdir():
    return extract(FMU)


def vrs(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def slave(md, unzipdir, name="a"):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return s


def start(s, v, radius=1e-3, scene=None, mode=None):
    s.setReal([v["de_radius"]], [radius])
    if scene:
        s.setString([v["scene"]], [scene])
    if mode:
        s.setInteger([v["input_mode"]], [mode])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()


def run(s, v, n, force=0.0):
    out = []
    for k in range(n):
        s.setReal([v["impactor_force"]], [force])
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        out.append(tuple(s.getReal([v["deflection"], v["contact_force"]])))
    return out


def test_validate_fmu_finds_no_problems():
    """fmpy's own validator (modelDescription.xml against the FMI 2.0 schema and rules: unique
    value references, causality/variability/initial combinations, units, start values) finds
    nothing to report."""
    assert validate_fmu(FMU) == []


@pytest.mark.parametrize(
    "scene,mode",
    [("three_point_bending", 1), ("three_point_bending", 2), ("three_point_bending", 3),
     ("laminated_beam", 1), ("laminated_beam", 2), ("laminated_beam", 3), ("cantilever", 1)],
)
def test_simulate_fmu_each_preset_and_input_mode(scene, mode):
    """fmpy's simulate_fmu runs every preset in every input mode it supports, with -100 N of
    impactor_force (force mode, and on the impactor in free mode) and a motion at -0.5 m/s, from
    0 to 100 us with outputs every 10 us: exactly the 11 samples at k H, finite, the glass moved,
    and the energy balance (kinetic + elastic - external work, at communication points) kept
    within 0.5% of the run's energy scale, the impactor's initial kinetic energy plus the largest
    |external_work|. 0.5% is the elastic bound of the Rust suite (tests/suite/stability.rs,
    tests/suite/drive.rs, docs/robustness.md, hard cases); measured at most 0.24% (three_point_bending in motion
    mode), 0.16% with the step load of force mode, 0.01% in free mode: the energy error of the
    central-difference scheme at contact events (supports and impactor), bounded and far below
    what an instability or a work term left out gives (100% or more)."""
    inputs = np.array([(0.0, -100.0, -0.5e-3 * 0.0, -0.5), (1e-4, -100.0, -0.5e-4, -0.5)],
                      dtype=[("time", np.float64), ("impactor_force", np.float64), ("impactor_position", np.float64), ("impactor_velocity", np.float64)])
    r = simulate_fmu(FMU, start_values={"scene": scene, "input_mode": mode, "de_radius": 1e-3}, stop_time=1e-4,
                     output_interval=H, input=inputs,
                     output=["deflection", "contact_force", "energy_balance", "kinetic_energy", "external_work"])
    assert len(r) == 11
    # sample times k H, to the rounding of k H (1e-20 s)
    assert np.all(np.abs(r["time"] - np.arange(11) * H) <= 1e-15), r["time"]
    assert all(np.all(np.isfinite(r[k])) for k in ["deflection", "contact_force", "energy_balance"])
    assert np.any(r["deflection"] != 0.0)
    scale = r["kinetic_energy"][0] + np.max(np.abs(r["external_work"]))
    drift = np.max(np.abs(r["energy_balance"] - r["energy_balance"][0]))
    assert scale > 0 and drift < 5e-3 * scale, f"{scene} mode {mode}: balance drift {drift:e} J of {scale:e} J"


@pytest.mark.parametrize("mode", [2, 3])
def test_modes_that_need_an_impactor_are_refused_for_the_cantilever(mode, capsys):
    """Motion (2) and free (3) act on an impactor, which the cantilever does not have: the FMU
    returns fmi2Error from fmi2ExitInitializationMode (where the model is built), which fmpy
    raises as FMICallException, and logs why (fmpy prints the log message)."""
    with pytest.raises(FMICallException) as e:
        simulate_fmu(FMU, start_values={"scene": "cantilever", "input_mode": mode, "de_radius": 1e-3}, stop_time=1e-5, output_interval=1e-5)
    assert (e.value.function, e.value.status) == ("fmi2ExitInitializationMode", 3)
    log = capsys.readouterr().out
    assert "needs an impactor, which scene 'cantilever' does not have" in log, log


def test_two_interleaved_instances_give_the_same_results_as_one(md, unzipdir):
    """Instances share nothing: two instances of the default scene stepped alternately in one
    process give, bit for bit, the deflection and contact force of a single instance run alone
    (exact equality: the same arithmetic on the same inputs)."""
    v = vrs(md)
    one = slave(md, unzipdir, "one")
    start(one, v)
    ref = run(one, v, 5)
    one.terminate()
    one.freeInstance()
    a, b = slave(md, unzipdir, "a"), slave(md, unzipdir, "b")
    start(a, v)
    start(b, v)
    ra = []
    for k in range(5):
        for i, s in enumerate((a, b)):
            s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
            if i == 0:
                ra.append(tuple(s.getReal([v["deflection"], v["contact_force"]])))
    assert ra == ref
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def test_reset_and_rerun_and_state_round_trip_are_bit_identical(md, unzipdir):
    """fmi2Reset returns the instance to its instantiated state: re-initialised, it reproduces
    the first run bit for bit; and fmi2GetFMUstate / fmi2SetFMUstate restore the whole state, so
    the three steps after a restore repeat the three steps after the save exactly."""
    v = vrs(md)
    s = slave(md, unzipdir)
    start(s, v)
    first = run(s, v, 3)
    s.terminate()
    s.reset()
    start(s, v)
    assert run(s, v, 3) == first
    state = s.getFMUstate()
    on = []
    for k in range(3, 6):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        on.append(s.getReal([v["deflection"]])[0])
    s.setFMUstate(state)
    again = []
    for k in range(3, 6):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        again.append(s.getReal([v["deflection"]])[0])
    assert on == again
    s.freeFMUstate(state)
    s.terminate()
    s.freeInstance()


def expect_error(capsys, function, message, call):
    """`call` fails with fmi2Error (status 3) in `function` (fmpy's FMICallException) and the
    FMU logs `message` for it."""
    with pytest.raises(FMICallException) as e:
        call()
    assert (e.value.function, e.value.status) == (function, 3)
    log = capsys.readouterr().out
    assert message in log, log


def test_wrong_calls_are_errors_not_crashes(md, unzipdir, capsys):
    """Calls the FMU must refuse return fmi2Error with a logged reason, not a crash and not a
    different failure: a step before initialisation, an unknown value reference, a NaN input
    and a negative step; afterwards the instance still steps and its outputs are finite."""
    v = vrs(md)
    s = slave(md, unzipdir)
    expect_error(capsys, "fmi2DoStep", "not allowed in state Instantiated",
                 lambda: s.doStep(currentCommunicationPoint=0.0, communicationStepSize=H))
    expect_error(capsys, "fmi2SetReal", "unknown value reference 9999", lambda: s.setReal([9999], [1.0]))
    start(s, v)
    expect_error(capsys, "fmi2SetReal", "impactor_force = NaN is not finite",
                 lambda: s.setReal([v["impactor_force"]], [math.nan]))
    expect_error(capsys, "fmi2DoStep", "communicationStepSize = -1.0000000000000001e-5 s must be finite and > 0",
                 lambda: s.doStep(currentCommunicationPoint=0.0, communicationStepSize=-H))
    # still usable
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    assert math.isfinite(s.getReal([v["deflection"]])[0])
    s.terminate()
    s.freeInstance()


def test_load_run_unload_twenty_times(md):
    """Extracting the FMU, loading its library, one step of the default scene, freeing the
    instance and unloading the library, twenty times: nothing crashes or leaks from one load to
    the next, and every run gives finite outputs, bit-identical to the first (the library keeps
    no global state), with the impactor pushing on the glass."""
    v = vrs(md)
    runs = []
    for k in range(20):
        d = extract(FMU)
        s = slave(md, d, f"l{k}")
        start(s, v, radius=1e-3)
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        runs.append(tuple(s.getReal([v["deflection"], v["contact_force"], v["energy_balance"]])))
        s.terminate()
        s.freeInstance()
    assert all(math.isfinite(x) for x in runs[0]) and runs[0][1] > 0, runs[0]
    assert all(r == runs[0] for r in runs), runs


def test_serialized_state_continues_bit_for_bit_in_a_fresh_process(md, unzipdir, tmp_path):
    """A state serialized with fmi2SerializeFMUstate after three steps, deserialized in a new
    Python process (restore_state.py, a fresh load of the library), continues with the same
    deflection and contact force bits for the next three steps as the original instance: the
    serialized form holds values only, no pointers or process state."""
    import json
    import subprocess
    import sys

    v = vrs(md)
    s = slave(md, unzipdir)
    start(s, v)
    run(s, v, 3)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    s.freeFMUstate(state)
    (tmp_path / "state.bin").write_bytes(bytes(data))
    here = []
    for k in range(3, 6):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        here.append([x.hex() for x in s.getReal([v["deflection"], v["contact_force"]])])
    s.terminate()
    s.freeInstance()
    out = tmp_path / "out.json"
    helper = os.path.join(os.path.dirname(os.path.abspath(__file__)), "restore_state.py")
    subprocess.run([sys.executable, helper, FMU, str(tmp_path / "state.bin"), "3", "6", str(out)], check=True)
    assert json.loads(out.read_text()) == here


def test_fracture_outputs_through_fmpy():
    """The fracture preset at r = 1 mm (1 kg at 3.13 m/s): the crack outputs switch once, at the
    library's onset time, the balance includes the fracture energy, and fracture = false gives
    the elastic run with no crack.

    Onset: the library's value for this scene and r is the committed regression value of
    tests/suite/fracture.rs, 96.84 us (plain steps of dt = 143.46 ns, half the measured stability
    limit). The FMU takes each 10 us communication step in 70 equal internal steps of 142.86 ns
    instead, 0.42% shorter: a step cut by 20% moves this onset by 0.03 us (tests/suite/fracture.rs),
    so this one by ~0.001 us, and each run records the onset at the first of its step times at
    or after the bond's stress reached the strength, up to one step (0.14 us) late, so the two
    differ by less than one step. Measured: 96.857 us, 0.017 us after the library's. Tolerance
    0.2 us, about 1.4 steps (the pin is that of tests/suite/fracture.rs: when the library's onset
    moves, both are updated together).

    Balance: within 2% of the impact energy (4.9 J), the bound of tests/suite/fracture.rs through
    fracture (the bond state switches make the scheme's energy error first order in dt);
    measured 0.065% (3.2e-3 J), and the fracture energy (0.10 J) exceeds the drift, so the
    balance does account for it."""
    out = ["crack", "crack_time", "broken_bonds", "cracked_plies", "fracture_energy", "energy_balance", "kinetic_energy"]
    r = simulate_fmu(FMU, start_values={"scene": "three_point_bending_fracture", "de_radius": 1e-3},
                     stop_time=1.2e-4, output_interval=H, output=out)
    crack = r["crack"].astype(bool)
    assert crack[-1] and not crack[0]
    first = int(np.argmax(crack))
    assert np.all(crack[first:])
    t_onset = r["crack_time"][-1]
    # the output flips at the first communication point after the onset
    assert r["time"][first - 1] < t_onset <= r["time"][first] + 1e-12
    assert np.all(r["crack_time"][:first] == -1.0)
    assert abs(t_onset - 96.84e-6) <= 0.2e-6, t_onset
    assert r["broken_bonds"][-1] > 0 and r["cracked_plies"][-1] == 1
    e0 = r["energy_balance"][0]
    drift = np.max(np.abs(r["energy_balance"] - e0))
    assert drift < 0.02 * e0, drift
    assert r["fracture_energy"][-1] > drift, (r["fracture_energy"][-1], drift)
    elastic = simulate_fmu(FMU, start_values={"scene": "three_point_bending_fracture", "de_radius": 1e-3, "fracture": False},
                           stop_time=1.2e-4, output_interval=H, output=out)
    assert not np.any(elastic["crack"]) and np.all(elastic["crack_time"] == -1.0)
    assert np.all(elastic["broken_bonds"] == 0) and np.all(elastic["fracture_energy"] == 0.0)


def test_field_output_frames_read_by_vtk(tmp_path):
    """The VTK frames the FMU writes (its own legacy writer, binary) read back by VTK's own
    reader (vtkUnstructuredGridReader of the `vtk` wheel, ParaView's library): the fracture preset
    at r = 1 mm to 120 us, a frame every 40 us. Each frame holds the DEs as vertices, the bonds
    as lines between the same points and the hexahedra, every array finite; in the last frame
    exactly the FMU's own `broken_bonds` output of bonds is in state 2, and every DE at the end
    of a broken bond has damage 2."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    out = tmp_path / "frames"
    r = simulate_fmu(FMU, start_values={"scene": "three_point_bending_fracture", "de_radius": 1e-3,
                                        "field_output_directory": str(out), "field_output_interval": 4e-5},
                     stop_time=1.2e-4, output_interval=H, output=["broken_bonds"])
    broken = int(r["broken_bonds"][-1])
    assert broken > 0

    def read(name):
        reader = vtk.vtkUnstructuredGridReader()
        reader.SetFileName(str(out / name))
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
        reader.Update()
        return reader.GetOutput()

    for frame in range(4):
        de, bonds, fe = (read(f"{kind}_{frame:05}.vtk") for kind in ("de", "bonds", "fe"))
        n = de.GetNumberOfPoints()
        assert n > 0 and de.GetNumberOfCells() == n and bonds.GetNumberOfPoints() == n
        for grid, cell_type in ((de, 1), (bonds, 3), (fe, 12)):
            assert {grid.GetCellType(i) for i in range(grid.GetNumberOfCells())} == {cell_type}
            for data in (grid.GetPointData(), grid.GetCellData()):
                for k in range(data.GetNumberOfArrays()):
                    assert np.all(np.isfinite(vtk_to_numpy(data.GetArray(k))))
        assert fe.GetPointData().GetArray("displacement").GetNumberOfComponents() == 3
    state = vtk_to_numpy(bonds.GetCellData().GetArray("state"))
    damage = vtk_to_numpy(de.GetPointData().GetArray("damage"))
    assert set(np.unique(state)) <= {0.0, 1.0, 2.0}
    assert int(np.sum(state == 2.0)) == broken, (np.sum(state == 2.0), broken)
    ends = vtk_to_numpy(bonds.GetCells().GetConnectivityArray()).reshape(-1, 2)
    assert np.all(damage[ends[state == 2.0].ravel()] == 2.0)


def test_multi_rate_parameter_through_fmpy():
    """multi_rate = 2 on the fracture preset at r = 1 mm: 3390 of its 3600 hexahedra (those off
    the links, supports and impactor) step at twice the fine step, step_ratio reports 2 and
    stable_time_step the fine step, unchanged. The crack starts in the DE zone, which steps at
    dt either way, under a load the far field carries to it; the onset stays within 0.2 us (the
    tolerance of test_fracture_outputs_through_fmpy, 1.4 fine steps) of the single-rate run's,
    and the balance within 2% of the impact energy, the fracture runs' bound there. Measured:
    the same onset to 1 ns (96.857 us), peak force 7134 N in both, drift 4.9e-3 J (0.10%)."""
    out = ["crack_time", "energy_balance", "stable_time_step", "step_ratio", "contact_force"]
    start = {"scene": "three_point_bending_fracture", "de_radius": 1e-3}
    single = simulate_fmu(FMU, start_values=start, stop_time=1.2e-4, output_interval=H, output=out)
    multi = simulate_fmu(FMU, start_values={**start, "multi_rate": 2}, stop_time=1.2e-4, output_interval=H, output=out)
    assert np.all(single["step_ratio"] == 1) and np.all(multi["step_ratio"] == 2)
    assert np.all(multi["stable_time_step"] == single["stable_time_step"])
    e0 = multi["energy_balance"][0]
    drift = np.max(np.abs(multi["energy_balance"] - e0))
    onset = (multi["crack_time"][-1], single["crack_time"][-1])
    print(f"multi-rate fracture preset: onset {onset[0] * 1e6:.3f} us (single rate {onset[1] * 1e6:.3f} us), "
          f"peak force {np.max(multi['contact_force']):.1f} N ({np.max(single['contact_force']):.1f}), "
          f"balance drift {drift:.2e} J of {e0:.2f} J")
    assert onset[1] > 0 and abs(onset[0] - onset[1]) <= 0.2e-6, onset
    assert drift < 0.02 * e0, drift


def test_sphere_headform_at_11_m_s_with_auto_zone_scene_file(unzipdir, tmp_path):
    """A scene file of our own, made from the packaged fracture preset: a 4.5 kg sphere of radius
    82.5 mm (an adult headform) at 11 m/s, DE zone `auto`, set by absolute path. The glass must
    crack under the head, stay finite, and keep its energy balance (fracture included) within 2%
    of the impact energy (272 J): the hard case stays stable. 2%: an instability grows the energy
    without bound, so any bound far under 100% catches it; the central-difference error of a
    stable run is far smaller (measured 9.5e-3 J, 0.003%)."""
    text = open(os.path.join(unzipdir, "resources", "three_point_bending_fracture.toml")).read()
    text = text.replace("[impactor.shape.block]\nsize = [0.004, 0.004, 0.01]", "[impactor.shape.sphere]\nradius = 0.0825")
    text = text.replace("mass = 1.0", "mass = 4.5").replace("initial_velocity = -3.13", "initial_velocity = -11.0")
    assert "sphere" in text and "mass = 4.5" in text and "-11.0" in text
    path = tmp_path / "headform.toml"
    path.write_text(text)
    out = ["contact_force", "deflection", "crack", "crack_time", "energy_balance", "fracture_energy"]
    r = simulate_fmu(FMU, start_values={"scene": str(path), "de_radius": 1e-3, "de_zone": "auto"},
                     stop_time=1e-4, output_interval=H, output=out)
    assert all(np.all(np.isfinite(r[k])) for k in ["contact_force", "deflection", "energy_balance"])
    assert r["crack"][-1] and 0 < r["crack_time"][-1] < 1e-4
    assert np.max(r["contact_force"]) > 0
    impact = 0.5 * 4.5 * 11.0 ** 2
    drift = np.max(np.abs(r["energy_balance"] - r["energy_balance"][0]))
    print(f"headform: onset {r['crack_time'][-1] * 1e6:.1f} us, peak contact force {np.max(r['contact_force']):.0f} N, "
          f"fracture energy {r['fracture_energy'][-1]:.3f} J, balance drift {drift:.2e} J of {impact:.0f} J")
    assert drift < 0.02 * impact, drift


@pytest.mark.parametrize("zone", ["none", "whole", "auto"])
def test_de_zone_parameter_overrides_the_scene(zone):
    """FE only, DE only (supports pressing on DE cells) and the auto zone through fmpy, on the
    elastic preset with a converged coupling (gamma = 1/mm): the deflection at 50 us agrees with
    the preset's own zone to 1%, the difference of two discretisations each ~0.5% from
    Euler-Bernoulli (tests/suite/cantilever.rs); measured: 0.10%, 0.11%, 0.06%."""
    out = ["deflection", "contact_force"]
    start = {"de_radius": 1e-3, "penalty_scale": 1.0}
    base = simulate_fmu(FMU, start_values=start, stop_time=5e-5, output_interval=H, output=out)
    r = simulate_fmu(FMU, start_values={**start, "de_zone": zone}, stop_time=5e-5, output_interval=H, output=out)
    assert np.all(np.isfinite(r["deflection"])) and r["deflection"][-1] < 0
    assert abs(r["deflection"][-1] / base["deflection"][-1] - 1) < 0.01


def half_sine_hic(a, tau, window=0.015):
    """HIC of a half-sine pulse a sin(pi t / tau) (a in g): the best window of each length is
    centred, HIC(u) = (2 tau / pi) a^2.5 sin(u)^2.5 / u^1.5 with u = pi s / (2 tau), largest where
    tan u = 5 u / 3 (bisection here), or at the longest window allowed."""
    lo, hi = 0.9, 1.2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if math.tan(mid) - 5 * mid / 3 < 0 else (lo, mid)
    u = min(0.5 * (lo + hi), math.pi * window / (2 * tau))
    s = 2 * tau * u / math.pi
    return s * (2 * a * tau / (math.pi * s) * math.sin(u)) ** 2.5, s


def test_hic15_of_a_half_sine_force_through_fmpy(md, unzipdir):
    """Force mode on the default scene (r = 1 mm): impactor_force is a 2 ms half-sine of 80 g on
    the scene's 0.125 kg impactor, held at its mid-step value over each 10 us communication step.
    impactor_acceleration is -impactor_force / impactor_mass at every point (1e-12), and hic15 is
    the half-sine's closed form: the steps and the samples (both 10 us) err by O((h / tau)^2) =
    2.5e-5; the CFC 1000 filter takes off the pulse's content above ~2 kHz, which lowers the HIC
    by a measured 7.0e-4 (bound 3e-3: the filter's share, not the discretisation's, sets it). The
    window is centred on the peak to a sample."""
    v = vrs(md)
    s = slave(md, unzipdir)
    start(s, v, scene="three_point_bending", mode=1)
    mass = s.getReal([v["impactor_mass"]])[0]
    tau, a_g = 2e-3, 80.0
    closed, window = half_sine_hic(a_g, tau)
    g = 9.80665
    for k in range(int(round(3e-3 / H))):
        t_mid = (k + 0.5) * H
        f = -mass * a_g * g * math.sin(math.pi * t_mid / tau) if t_mid < tau else 0.0
        s.setReal([v["impactor_force"]], [f])
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        acc = s.getReal([v["impactor_acceleration"]])[0]
        assert abs(acc + f / mass) <= 1e-12 * max(abs(f / mass), 1.0), (k, acc, f)
    hic, t1, t2 = s.getReal([v["hic15"], v["hic_t1"], v["hic_t2"]])
    s.terminate()
    s.freeInstance()
    print(f"half-sine {a_g} g over {tau * 1e3} ms through the FMU: hic15 {hic:.4f} over [{t1 * 1e3:.3f}, "
          f"{t2 * 1e3:.3f}] ms; closed form {closed:.4f} over {window * 1e3:.3f} ms ({hic / closed - 1:+.2e})")
    assert abs(hic / closed - 1) < 3e-3, (hic, closed)
    assert abs(0.5 * (t1 + t2) - 0.5 * tau) <= 1e-5, (t1, t2)


def test_impactor_acceleration_is_contact_force_over_mass_in_free_mode(md, unzipdir):
    """Free mode on the default scene: at every communication point impactor_acceleration is
    contact_force / impactor_mass (the same force evaluation, 1e-12); hic15 is 0 and its window
    -1 before the second sample, positive with t1 < t2 <= t after it. (hic15 may fall as well as
    rise: the record so far is filtered as a record that ends now, and the backward pass
    changes its last few milliseconds as samples arrive.)"""
    v = vrs(md)
    s = slave(md, unzipdir)
    start(s, v, scene="three_point_bending", mode=3)
    mass = s.getReal([v["impactor_mass"]])[0]
    assert s.getReal([v["hic15"], v["hic_t1"], v["hic_t2"]]) == [0.0, -1.0, -1.0]
    last = 0.0
    for k in range(50):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        f, acc, hic, t1, t2 = s.getReal([v[n] for n in ["contact_force", "impactor_acceleration", "hic15", "hic_t1", "hic_t2"]])
        assert abs(acc - f / mass) <= 1e-12 * max(abs(f / mass), 1.0), (k, acc, f)
        # (a window needs two samples; the channel holds the acceleration to half a step
        # before the point, so the second completes after the third communication step)
        assert k < 2 or (hic > 0 and 0 <= t1 < t2 <= (k + 1) * H), (k, hic, t1, t2)
        last = hic
    s.terminate()
    s.freeInstance()
    print(f"default scene, free mode, 0.5 ms: hic15 {last:.4g}")
    assert last > 0


def test_accuracy_parameter_through_fmpy(md, unzipdir, capsys):
    """accuracy = draft on the fracture preset is the preset at twice its r = 0.5 mm, bit for bit
    the run with de_radius = 1e-3 (the same step, force history and crack onset, 96.857 us as in
    test_multi_rate_parameter_through_fmpy); an explicit de_radius wins over the level
    (converged with de_radius = 1e-3 is that run again); an unknown level is refused with its
    reason logged, and the instance is freed."""
    out = ["crack_time", "contact_force", "stable_time_step"]

    def run(start):
        start = {"scene": "three_point_bending_fracture", **start}
        return simulate_fmu(FMU, start_values=start, stop_time=1.2e-4, output_interval=H, output=out)

    r1 = run({"de_radius": 1e-3})
    for start in [{"accuracy": "draft"}, {"accuracy": "converged", "de_radius": 1e-3}]:
        r = run(start)
        for k in out:
            assert np.array_equal(r[k], r1[k]), (start, k)
    assert 96.8e-6 < r1["crack_time"][-1] < 96.9e-6, r1["crack_time"][-1]
    s = slave(md, unzipdir)
    expect_error(capsys, "fmi2SetString", "accuracy = 'fine' is not draft, balanced or converged",
                 lambda: s.setString([vrs(md)["accuracy"]], ["fine"]))
    s.freeInstance()
