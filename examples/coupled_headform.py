#!/usr/bin/env python3
"""The glass FMU in motion mode coupled to the partner headform FMU (examples/headform) by a
co-simulation master in fmpy, against the glass FMU's own free mode.

Each communication step h (Gauss-Seidel, glass first): the headform's contact surface position
and velocity go to the glass FMU's `impactor_position` / `impactor_velocity`; the glass steps and
returns `mean_contact_force`, its impulse on the head over the step divided by h; the headform
steps under that force held and returns its new surface. (The point value `contact_force` at
the step's end, held over the next step, does not conserve momentum: with the plate ringing
under the head it was off by 27% at h = 10 us and by 5% at 2.5 us on the plate of docs/head-injury.md.) The
glass FMU's `hic15` is computed inside it at every internal step from `contact_force /
impactor_mass` (motion mode), the headform's skull acceleration behind a massless skin.

With a rigid skin (`--rigid-skin`) the coupled system is the glass FMU's free mode (its rigid
sphere integrated inside, at the internal step), so the coupled HIC15 converges to the free
mode's as h -> 0; the master's explicit coupling errs by O(h) (the force is held over a step).

With the certified vinyl skin (the default) the pair runs in force mode instead (in motion mode
a compliant skin is an algebraic loop through the glass's stiff contact penalty that the explicit
coupling cannot carry; examples/headform/headform.py says why): each step the headform reads the
glass's `deflection` at the impact point (the master moves the scene's probe there, on the top
surface), integrates its skull under the skin force F = k max(0, w - y)^n with the glass held,
and returns the step's mean force; the glass FMU steps under it (`impactor_force`, applied on
the sphere's footprint) and computes `hic15` from -impactor_force / impactor_mass, the skull's
accelerometer. No closed form stands behind this pair: it converges to itself as h -> 0
(self-convergence: the differences between halvings shrink), and the skin's compliance lowers
HIC15 against the rigid sphere's free mode.

    python examples/coupled_headform.py --scene target/small_plate.toml --duration 3e-3 --steps 4e-5,2e-5,1e-5 --rigid-skin
"""

import argparse
import math
import os
import tempfile
import time
import tomllib
import zipfile

import tomli_w

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))


def slave(path, name):
    md = read_model_description(path)
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return s, {v.name: v.valueReference for v in md.modelVariables}


def glass_instance(glass_fmu, scene, mode, mass, velocity, threads, name):
    s, v = slave(glass_fmu, name)
    s.setString([v["scene"]], [scene])
    s.setInteger([v["input_mode"], v["threads"]], [mode, threads])
    s.setReal([v["impactor_mass"], v["impactor_initial_velocity"]], [mass, velocity])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, v


def free_mode(glass_fmu, scene, duration, h, mass=4.5, velocity=-11.1, threads=0):
    """The glass FMU alone: its rigid sphere integrated inside (the reference)."""
    g, gv = glass_instance(glass_fmu, scene, 3, mass, velocity, threads, "free")
    peak = 0.0
    for k in range(round(duration / h)):
        g.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        peak = max(peak, g.getReal([gv["contact_force"]])[0])
    hic, t1, t2 = g.getReal([gv["hic15"], gv["hic_t1"], gv["hic_t2"]])
    g.terminate()
    g.freeInstance()
    return {"hic15": hic, "hic_t1": t1, "hic_t2": t2, "peak_force": peak}


def finish(g, gv, head, peak, skin):
    """Ends a coupled run: the glass FMU's HIC15 and window, the peak force and the skin's
    largest compression; both instances terminated and freed."""
    hic, t1, t2 = g.getReal([gv["hic15"], gv["hic_t1"], gv["hic_t2"]])
    for s in (g, head):
        s.terminate()
        s.freeInstance()
    return {"hic15": hic, "hic_t1": t1, "hic_t2": t2, "peak_force": peak, "max_skin_compression": skin}


def coupled(glass_fmu, head_fmu, scene, duration, h, rigid_skin=False, mass=4.5, velocity=-11.1, threads=0):
    """The two FMUs coupled at communication step h; the glass FMU's HIC15 and the peak force."""
    g, gv = glass_instance(glass_fmu, scene, 2, mass, velocity, threads, "glass")
    head, hv = slave(head_fmu, "headform")
    head.setReal([hv["mass"], hv["initial_velocity"]], [mass, velocity])
    if rigid_skin:
        head.setReal([hv["skin_exponent"]], [0.0])
    head.setupExperiment(startTime=0.0)
    head.enterInitializationMode()
    head.exitInitializationMode()
    position, surface_velocity = 0.0, velocity
    peak = 0.0
    skin = 0.0
    for k in range(round(duration / h)):
        t = k * h
        g.setReal([gv["impactor_position"], gv["impactor_velocity"]], [position, surface_velocity])
        g.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        # the glass's impulse on the head over the step, as a force held over it: the head gains
        # exactly the momentum the glass lost (the point value contact_force at t + h would not)
        force, mean = g.getReal([gv["contact_force"], gv["mean_contact_force"]])
        head.setReal([hv["contact_force"]], [mean])
        head.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        position, surface_velocity, d = head.getReal([hv["surface_position"], hv["surface_velocity"], hv["skin_compression"]])
        peak = max(peak, force)
        skin = max(skin, d)
    return finish(g, gv, head, peak, skin)


def skin_scene(glass_fmu, scene, directory, skull_radius=0.0825, skin_compression=3.76e-3):
    """The scene (a preset of the glass FMU or a TOML file) for the force-mode coupling, written
    to `directory`; its path. Its probe moves to the impact point on the top surface, and the
    skin's force goes on a square patch there of the area of Hertz's contact circle, pi R d (R
    the skull's radius, m; d the skin's compression at the certification drop's peak, m: 3.76 mm
    for the certified skin). In force mode without a patch the glass FMU would spread the force
    over the sphere's whole reach, the entire top surface."""
    if scene.endswith(".toml"):
        with open(scene, "rb") as f:
            s = tomllib.load(f)
    else:
        with zipfile.ZipFile(glass_fmu) as z:
            s = tomllib.loads(z.read(f"resources/{scene}.toml").decode())
    imp = s["impactor"]
    top = sum(p["thickness"] for p in s["plies"])
    z = imp.get("center_z", s["width"] / 2)
    s["probe"] = [imp["center_x"], top, z]
    side = math.sqrt(math.pi * skull_radius * skin_compression)
    s["force_patch"] = {"x": imp["center_x"], "z": z, "size": [side, side], "peak": 0.0, "rise_time": 1e-3}
    path = os.path.join(directory, f"{s['name']}_skin.toml")
    with open(path, "wb") as f:
        tomli_w.dump(s, f)
    return path


def coupled_skin(glass_fmu, head_fmu, scene, duration, h, mass=4.5, velocity=-11.1, threads=0):
    """The glass FMU in force mode under the headform's certified skin; the glass FMU's HIC15
    (from -impactor_force / impactor_mass) and the peak skin force. `scene` must have its probe
    at the impact point on the top surface (`skin_scene`)."""
    g, gv = glass_instance(glass_fmu, scene, 1, mass, velocity, threads, "glass")
    head, hv = slave(head_fmu, "headform")
    head.setReal([hv["mass"], hv["initial_velocity"]], [mass, velocity])
    head.setInteger([hv["glass_input_mode"]], [1])
    head.setupExperiment(startTime=0.0)
    head.enterInitializationMode()
    head.exitInitializationMode()
    deflection, peak, skin = 0.0, 0.0, 0.0
    for k in range(round(duration / h)):
        t = k * h
        head.setReal([hv["glass_deflection"]], [deflection])
        head.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        force, d = head.getReal([hv["skin_force"], hv["skin_compression"]])
        g.setReal([gv["impactor_force"]], [force])
        g.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        deflection = g.getReal([gv["deflection"]])[0]
        peak = max(peak, -force)
        skin = max(skin, d)
    return finish(g, gv, head, peak, skin)


def container(glass_fmu, head_fmu, scene, h, directory, mass=4.5, velocity=-11.1):
    """The force-mode pair (the certified skin) packaged into one FMU by fmu-manipulation-toolbox's
    `fmucontainer`: the headform first, then the glass, at step h (its `-sequential` mode, the
    Gauss-Seidel order of `coupled_skin`), linked skin_force -> impactor_force and deflection ->
    glass_deflection, the glass's hic15, hic_t1, hic_t2 and the skin force as outputs. `scene`
    from `skin_scene` (an absolute path: the container passes it to the glass FMU as it is).
    Returns the container's path."""
    import shutil
    import subprocess
    import sys

    for f in (glass_fmu, head_fmu):
        shutil.copy(f, directory)
    glass, head = os.path.basename(glass_fmu), os.path.basename(head_fmu)
    rules = [
        ("FMU", head, "", "", ""),
        ("FMU", glass, "", "", ""),
        ("LINK", head, "skin_force", glass, "impactor_force"),
        ("LINK", glass, "deflection", head, "glass_deflection"),
        ("START", glass, "scene", os.path.abspath(scene), ""),
        ("START", glass, "input_mode", "1", ""),
        ("START", glass, "impactor_mass", repr(mass), ""),
        ("START", glass, "impactor_initial_velocity", repr(velocity), ""),
        ("START", head, "mass", repr(mass), ""),
        ("START", head, "initial_velocity", repr(velocity), ""),
        ("START", head, "glass_input_mode", "1", ""),
    ] + [("OUTPUT", glass, port, "", "") for port in ("hic15", "hic_t1", "hic_t2", "deflection")] + [
        ("OUTPUT", head, port, "", "") for port in ("skin_force", "skull_acceleration", "skin_compression")]
    with open(os.path.join(directory, "headform_on_glass.csv"), "w") as f:
        f.write("rule;from_fmu;from_port;to_fmu;to_port\n")
        f.writelines(";".join(r) + "\n" for r in rules)
    tool = os.path.join(os.path.dirname(sys.executable), "fmucontainer")
    subprocess.run([tool, "-container", f"headform_on_glass.csv:{h!r}", "-sequential", "-no-auto-link",
                    "-no-auto-input", "-no-auto-output"], cwd=directory, check=True, capture_output=True)
    return os.path.join(directory, "headform_on_glass.fmu")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--glass", default=os.path.join(TARGET, "fmu", "LaminatedGlass.fmu"))
    p.add_argument("--headform", default=os.path.join(TARGET, "fmu", "Headform.fmu"))
    p.add_argument("--scene", default="windshield_headform")
    p.add_argument("--duration", type=float, default=10e-3)
    p.add_argument("--steps", default="4e-5,2e-5,1e-5", help="communication steps, s")
    p.add_argument("--rigid-skin", action="store_true")
    p.add_argument("--threads", type=int, default=0)
    a = p.parse_args(argv)
    steps = [float(v) for v in a.steps.split(",")]
    t0 = time.perf_counter()
    ref = free_mode(a.glass, a.scene, a.duration, min(steps), threads=a.threads)
    print(f"free mode (rigid sphere inside the glass FMU): HIC15 {ref['hic15']:.2f} over [{ref['hic_t1'] * 1e3:.3f}, "
          f"{ref['hic_t2'] * 1e3:.3f}] ms, peak force {ref['peak_force']:.0f} N ({time.perf_counter() - t0:.1f} s)")
    print("| h (s) | HIC15 | vs free mode | vs the previous h | peak force (N) | skin compression (mm) | wall (s) |\n"
          "|---|---|---|---|---|---|---|")
    rows = []
    work = tempfile.mkdtemp()
    skin_toml = None if a.rigid_skin else skin_scene(a.glass, a.scene, work)
    for h in steps:
        t0 = time.perf_counter()
        if a.rigid_skin:
            r = coupled(a.glass, a.headform, a.scene, a.duration, h, True, threads=a.threads)
        else:
            r = coupled_skin(a.glass, a.headform, skin_toml, a.duration, h, threads=a.threads)
        r["h"], r["wall"] = h, time.perf_counter() - t0
        previous = f"{r['hic15'] / rows[-1]['hic15'] - 1:+.2e}" if rows else "-"
        rows.append(r)
        print(f"| {h:.0e} | {r['hic15']:.2f} | {r['hic15'] / ref['hic15'] - 1:+.2e} | {previous} | {r['peak_force']:.0f} | "
              f"{r['max_skin_compression'] * 1e3:.2f} | {r['wall']:.1f} |", flush=True)
    return ref, rows


if __name__ == "__main__":
    main()
