#!/usr/bin/env python3
"""The glass FMU in the co-simulation hosts our users have, each driving the same cases, the
outputs compared bit for bit: fmpy, libcosim (libcosimpy, DNV's engine of the Open Simulation
Platform, from PyPI), an FMU container (fmu-manipulation-toolbox's fmucontainer, run by fmpy) and
OMSimulator (where it is installed: `import OMSimulator`).

The hosts form their communication times differently: fmpy's simulate_fmu as start + (n + 1) h,
this script's fmpy master by repeated addition, libcosim from integer nanoseconds; the FMU
snaps each point to its clock of whole nanoseconds (docs/hosts.md), so each case must give the
same bits everywhere. Cases (`CASES`):

* default: the default scene at r = 1 mm, 0.1 ms in steps of 1e-5 s;
* costly: windshield_headform with its DE zone (de_zone = auto), two steps: its estimated cost is logged as a
  warning at initialisation, which returns fmi2OK (a host that fails on any other status starts);
* beam_draft: laminated_beam at draft in free mode, 0.1 ms: the upper ply cracks at 77.7 us,
  after which last-bit differences in the internal step would grow;
* motion_pair: the glass in motion mode and the headform of examples/headform (pythonfmu, a
  rigid 1 kg skull at 3.13 m/s, the beam's own impactor) coupled as libcosim's fixed-step
  algorithm couples (Jacobi: both step, then the outputs pass to the inputs; at initialisation
  the outputs pass once in initialisation mode); no output of the glass depends on an input, so
  no host sees an algebraic loop;
* unknown_scene: scene = 'no_such_scene' is refused with our message naming it and the known
  presets (libcosim aborts its process on the refusal: every libcosim case runs in a subprocess);
* cut_short: do_step_time_limit = 1e-300 s: the first step stops after one internal step
  (fmi2Discard, logged under logStatusDiscard) at the same fmi2LastSuccessfulTime.

    python examples/host_checks.py                       # fmpy, libcosim and a container, every case
    python examples/host_checks.py --hosts fmpy,omsimulator --cases beam_draft
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
GLASS = os.path.join(TARGET, "fmu", "LaminatedGlass.fmu")
HEADFORM_PY = os.path.join(ROOT, "examples", "headform", "headform.py")

# Each case: the glass's start values, the number of steps of h_ns nanoseconds, the headform's
# start values for a coupled pair (None: the glass alone) and what the run must end in.
CASES = {
    "default": {"glass": {"de_radius": 1e-3}, "steps": 10, "h_ns": 10_000, "headform": None, "expect": "ok"},
    "costly": {"glass": {"scene": "windshield_headform", "de_zone": "auto"}, "steps": 2, "h_ns": 10_000, "headform": None, "expect": "ok"},
    "beam_draft": {"glass": {"scene": "laminated_beam", "accuracy": "draft", "input_mode": 3}, "steps": 10,
                   "h_ns": 10_000, "headform": None, "expect": "ok"},
    "motion_pair": {"glass": {"scene": "laminated_beam", "accuracy": "draft", "input_mode": 2, "impactor_mass": 1.0},
                    "steps": 10, "h_ns": 10_000, "expect": "ok",
                    "headform": {"mass": 1.0, "initial_velocity": -3.13, "skin_exponent": 0.0, "glass_input_mode": 2}},
    "unknown_scene": {"glass": {"scene": "no_such_scene"}, "steps": 1, "h_ns": 10_000, "headform": None,
                      "expect": "refused"},
    "cut_short": {"glass": {"de_radius": 1e-3, "do_step_time_limit": 1e-300}, "steps": 1, "h_ns": 10_000,
                  "headform": None, "expect": "discarded"},
}

# The pair's connections: (from FMU, output) -> (to FMU, input).
LINKS = [(("headform", "surface_position"), ("glass", "impactor_position")),
         (("headform", "surface_velocity"), ("glass", "impactor_velocity")),
         (("glass", "mean_contact_force"), ("headform", "contact_force"))]

# What the hosts must log for the refused and discarded cases.
MESSAGES = {"unknown_scene": "scene = 'no_such_scene': unknown scene preset 'no_such_scene' (known: ",
            "cut_short": "do_step_time_limit = 1e-300 s reached at "}


def outputs_of(fmu):
    """The FMU's outputs: (name, type, value reference), in the model description's order."""
    from fmpy import read_model_description

    md = read_model_description(fmu)
    return [(v.name, v.type, v.valueReference) for v in md.modelVariables if v.causality == "output"]


def build_headform(directory):
    """examples/headform built with pythonfmu into `directory`; its path."""
    exe = os.path.join(os.path.dirname(sys.executable), "pythonfmu")
    subprocess.run([exe, "build", "-f", HEADFORM_PY, "-d", directory], check=True, cwd=directory, capture_output=True)
    return os.path.join(directory, "Headform.fmu")


def encode(value):
    """A value as text that keeps every bit: float.hex for a Real, an int for an Integer or a
    Boolean (libcosim gives a Boolean as 0 or 1)."""
    return float(value).hex() if isinstance(value, float) else repr(int(value))


def result(status, rows, messages, last_time=None):
    """A host's run: how it ended, the glass's outputs after each step ({name: [encoded]}), the
    glass's log messages, and fmi2LastSuccessfulTime after a discarded step (encoded)."""
    return {"status": status, "outputs": rows, "messages": messages, "last_successful_time": last_time}


# ---------------------------------------------------------------------------------------------
# fmpy


def fmpy_run(case, glass=GLASS, headform=None):
    """The case in fmpy: the glass alone through simulate_fmu (its own time arithmetic), a pair
    through a Jacobi master that forms t by repeated addition."""
    c = CASES[case]
    messages = []

    def logger(component, instance, status, category, message):
        messages.append(message.decode())

    outs = outputs_of(glass)
    try:
        if c["headform"] is not None:
            return fmpy_pair(case, glass, headform, outs, messages, logger)
        if c["expect"] == "discarded":
            return fmpy_discarded(c, glass, outs, messages, logger)
        return fmpy_alone(c, glass, outs, messages, logger)
    finally:
        restore_fmpy_logger()


def fmpy_alone(c, glass, outs, messages, logger):
    """The glass alone through simulate_fmu, on an instance with `logger`."""
    from fmpy import simulate_fmu
    from fmpy.fmi1 import FMICallException

    h = c["h_ns"] / 1e9
    s, _ = instantiate(glass, "glass", logger)
    try:
        r = simulate_fmu(glass, start_values=c["glass"], stop_time=c["steps"] * h, output_interval=h,
                         output=[o[0] for o in outs], fmu_instance=s, terminate=True)
    except FMICallException as e:
        return result(f"refused in {e.function}", {}, messages)
    finally:
        s.freeInstance()
    # row 0 is the initial point; libcosim observes after each step
    return result("ok", {name: [encode(r[name][k].item()) for k in range(1, c["steps"] + 1)] for name, _, _ in outs},
                  messages)


def set_values(s, variables, values):
    """Sets {name: value} on an fmpy slave with `variables` {name: (type, value reference)}."""
    for name, value in values.items():
        ty, vr = variables[name]
        {"Real": s.setReal, "Integer": s.setInteger, "Boolean": s.setBoolean, "String": s.setString}[ty]([vr], [value])


def get_value(s, variables, name):
    """The value of `name` on an fmpy slave with `variables`."""
    ty, vr = variables[name]
    return {"Real": s.getReal, "Integer": s.getInteger, "Boolean": s.getBoolean, "String": s.getString}[ty]([vr])[0]


def fmpy_discarded(c, glass, outs, messages, logger):
    """The glass alone, one step that the FMU discards: its status, outputs and last time."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import fmi2LastSuccessfulTime

    s, v = instantiate(glass, "glass", logger)
    set_values(s, v, c["glass"])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    try:
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=c["h_ns"] / 1e9)
        status = "ok"
    except FMICallException as e:
        status = "discarded" if e.status == 2 else f"status {e.status}"
    last = s.getRealStatus(fmi2LastSuccessfulTime)
    rows = {name: [encode(get_value(s, v, name))] for name, _, _ in outs}
    s.terminate()
    s.freeInstance()
    return result(status, rows, messages, encode(last))


# The ctypes callbacks handed to FMUs: fmpy's printf proxy (fmpy.logging) keeps the last logger it
# was given in a global of its own, for every FMU of the process, so each must outlive its run.
_ALIVE = []


def callbacks(logger):
    """fmi2CallbackFunctions passing the FMU's messages to `logger(component, instance, status,
    category, message)`, formatted by fmpy's printf proxy as simulate_fmu does; kept alive."""
    from ctypes import byref

    from fmpy import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))
    _ALIVE.append(cb)
    return cb


def restore_fmpy_logger():
    """Points fmpy's printf proxy back at fmpy's own printLogMessage, as it is at import: FMUs
    instantiated later with fmpy's default callbacks then print their messages (and do not reach
    a logger of ours; fmpy's simulate_fmu(logger=...) leaves the proxy at a logger that is freed
    when the call returns, and the next FMU that logs crashes the process)."""
    from fmpy.fmi2 import printLogMessage

    callbacks(printLogMessage)


def instantiate(path, name, logger=None):
    """An fmpy slave of the FMU at `path`, instantiated (its messages to `logger`), and its
    variables by name: (type, value reference)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(path)
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    s.instantiate(loggingOn=False, callbacks=None if logger is None else callbacks(logger))
    return s, {v.name: (v.type, v.valueReference) for v in md.modelVariables}


def fmpy_pair(case, glass, headform, outs, messages, logger):
    """libcosim's fixed-step coupling (its fixed_step_algorithm), in fmpy: the start values set
    before initialisation; at the end of initialisation each FMU's outputs pass to the other's
    inputs; then every step both FMUs step from the same communication point (Jacobi) and their
    outputs pass to the inputs. t by repeated addition, where libcosim counts nanoseconds."""
    c = CASES[case]
    fmus = {}
    for name, path, start in (("glass", glass, c["glass"]), ("headform", headform, c["headform"])):
        s, v = instantiate(path, name, logger if name == "glass" else None)
        set_values(s, v, start)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        fmus[name] = (s, v)

    def transfer():
        values = [get_value(*fmus[src], out) for (src, out), _ in LINKS]
        for ((_, _), (dst, inp)), value in zip(LINKS, values):
            set_values(*fmus[dst], {inp: value})

    for s, _ in fmus.values():
        s.exitInitializationMode()
    transfer()
    h = c["h_ns"] / 1e9
    t = 0.0
    rows = {name: [] for name, _, _ in outs}
    for _ in range(c["steps"]):
        for s, _ in fmus.values():
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        transfer()
        for name, _, _ in outs:
            rows[name].append(encode(get_value(*fmus["glass"], name)))
    for s, _ in fmus.values():
        s.terminate()
        s.freeInstance()
    return result("ok", rows, messages)


# ---------------------------------------------------------------------------------------------
# libcosim (in a subprocess: it aborts its process on an FMU's error, and logs to stderr)


def in_subprocess(host, case, glass, headform, message_pattern):
    """Runs `case` in `host`'s worker (this script, `--worker host`) in a subprocess of its own
    directory: the result it printed, with the glass's messages found in its output by
    `message_pattern` and the host's output as `log`."""
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", host, "--cases", case, "--glass", os.path.abspath(glass)]
    if headform:
        cmd += ["--headform-fmu", os.path.abspath(headform)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=tempfile.mkdtemp())
    log = p.stdout + p.stderr
    messages = re.findall(message_pattern, log)
    lines = [line for line in p.stdout.splitlines() if line.startswith("{")]
    if not lines:
        return result(f"host ended with exit code {p.returncode}: {log[-500:]}", {}, messages) | {"log": log}
    return json.loads(lines[-1]) | {"messages": messages, "log": log}


def libcosim_run(case, glass=GLASS, headform=None):
    """The case in libcosim, in a subprocess: its result, with the glass's messages as libcosim
    logged them ("[FMI status=..., category=...] <message>")."""
    return in_subprocess("libcosim", case, glass, headform, r"\[FMI status=\w+, category=\w+\] (.*)")


def libcosim_worker(case, glass, headform):
    """One case in libcosim: the FMUs as local slaves of a fixed-step execution in nanoseconds,
    start values as initial values, the pair's connections, a last-value observer read after
    each step; prints the result as JSON."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message

    c = CASES[case]
    # the FMU's discard message is logged at libcosim's debug level
    log_output_level(CosimLogLevel.DEBUG)
    ex = CosimExecution.from_step_size(c["h_ns"])
    slaves, index = [], {}
    pairs = [("glass", glass, c["glass"])] + ([("headform", headform, c["headform"])] if c["headform"] else [])
    variables = {}
    for name, path, start in pairs:
        sl = CosimLocalSlave(fmu_path=path, instance_name=name)
        slaves.append(sl)
        index[name] = ex.add_local_slave(sl)
        variables[name] = {v.name.decode(): (v.type, v.reference) for v in ex.slave_variables(index[name])}
        for var, value in start.items():
            ty, vr = variables[name][var]
            set_initial = {0: ex.real_initial_value, 1: ex.integer_initial_value, 2: ex.string_initial_value,
                           3: ex.boolean_initial_value}[ty]
            set_initial(index[name], vr, value)
    if c["headform"]:
        for (src, out), (dst, inp) in LINKS:
            ex.connect_real_variables(index[src], variables[src][out][1], index[dst], variables[dst][inp][1])
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    outs = outputs_of(glass)
    rows = {name: [] for name, _, _ in outs}
    status = "ok"
    for _ in range(c["steps"]):
        if not ex.step():
            error = get_last_error_message()
            status = "discarded" if "Step not complete" in error else f"failed: {error}"
            break
        g = index["glass"]
        for name, ty, vr in outs:
            get = {"Real": observer.last_real_values, "Integer": observer.last_integer_values,
                   "Boolean": observer.last_boolean_values}[ty]
            rows[name].append(encode(get(g, [vr])[0]))
    print(json.dumps(result(status, rows, [])), flush=True)


# ---------------------------------------------------------------------------------------------
# OMSimulator (where it is installed)


def omsimulator_run(case, glass=GLASS, headform=None):
    """The case in OMSimulator (3.x, its Python package `OMSimulator` on PYTHONPATH), in a
    subprocess (OMSimulator writes a result file into its working directory): its result, with
    the glass's messages as OMSimulator printed them ("<level>: [fmi2<Status>]
    glass/<category>: <message>") and the algebraic loops it reported through the declared
    dependencies."""
    r = in_subprocess("omsimulator", case, glass, headform, r"\[fmi2\w+\] [\w.]*glass[\w.]*/\w+: (.*)")
    r["loops"] = re.findall(r"Alg\. loop.*", r["log"])
    return r


def omsimulator_worker(case, glass, headform):
    """One case in OMSimulator: the glass alone as an FMU model, a pair as an SSP (components
    `glass` and `headform`, OMSimulator's master algorithm for co-simulation FMUs). Start values
    are set after instantiation: OMSimulator 3.0 drops String start values set before it."""
    from OMSimulator import FMU, SSP, Capi, CRef

    c = CASES[case]
    h = c["h_ns"] / 1e9
    outs = outputs_of(glass)
    if c["headform"] is None:
        model = FMU(glass, instanceName="glass")
        model.startTime, model.stopTime, model.stepSize = 0.0, c["steps"] * h, h
        model.instantiate()
        name, get = "glass", lambda var: model.getValue(var)
        values = [(var, value) for var, value in c["glass"].items()]
        setters = [lambda var=var, value=value: model.setValue(var, value) for var, value in values]
    else:
        ssp = SSP()
        for component, path in (("glass", glass), ("headform", headform)):
            ssp.addResource(path, new_name=f"resources/{component}.fmu")
            ssp.addComponent(CRef("default", component), f"resources/{component}.fmu")
        for (src, out), (dst, inp) in LINKS:
            ssp.addConnection(CRef("default", src, out), CRef("default", dst, inp))
        model = ssp.instantiate()
        model.setFixedStepSize(h)
        model.setStopTime(c["steps"] * h)
        name = "model"
        get = lambda var: model.getValue(CRef("default", "glass", var))  # noqa: E731
        setters = [lambda comp=comp, var=var, value=value: model.setValue(CRef("default", comp, var), value)
                   for comp in ("glass", "headform") for var, value in c[comp].items()]
    for set_value in setters:
        try:
            set_value()
        except Exception as e:  # OMSimulator raises on the FMU's fmi2Error
            print(json.dumps(result(f"refused: {e}", {}, [])), flush=True)
            return
    try:
        model.initialize()
    except Exception as e:
        print(json.dumps(result(f"refused in initialisation: {e}", {}, [])), flush=True)
        return
    rows = {var: [] for var, _, _ in outs}
    status = "ok"
    for _ in range(c["steps"]):
        s = Capi.doStep(name)
        if s.name != "ok":
            status = "discarded" if s.name in ("discard", "warning", "error") and c["expect"] == "discarded" else s.name
            break
        for var, _, _ in outs:
            rows[var].append(encode(get(var)))
    print(json.dumps(result(status, rows, [])), flush=True)


# ---------------------------------------------------------------------------------------------
# An FMU container (fmu-manipulation-toolbox's fmucontainer), simulated by fmpy


def container_run(case, glass=GLASS, headform=None):
    """The case packaged by `fmucontainer` into one FMU at step h (the glass alone, or the pair
    in its default, parallel mode: Jacobi), with the case's start values, the glass's outputs as
    the container's; simulated by fmpy's simulate_fmu. The container's runtime forms the times
    it passes to the glass itself. Only cases that run ("ok")."""
    import shutil

    from fmpy import simulate_fmu

    c = CASES[case]
    if c["expect"] != "ok":
        return result("not run (a container runs cases that complete)", {}, [])
    directory = tempfile.mkdtemp()
    fmus = [("glass", glass)] + ([("headform", headform)] if c["headform"] else [])
    rules = []
    for name, path in fmus:
        shutil.copy(path, os.path.join(directory, f"{name}.fmu"))
        rules.append(("FMU", f"{name}.fmu", "", "", ""))
    if c["headform"]:
        rules += [("LINK", f"{src}.fmu", out, f"{dst}.fmu", inp) for (src, out), (dst, inp) in LINKS]
    for name, _ in fmus:
        rules += [("START", f"{name}.fmu", var, repr(value) if not isinstance(value, str) else value, "")
                  for var, value in c[name].items()]
    outs = outputs_of(glass)
    rules += [("OUTPUT", "glass.fmu", var, "", "") for var, _, _ in outs]
    with open(os.path.join(directory, "case.csv"), "w") as f:
        f.write("rule;from_fmu;from_port;to_fmu;to_port\n")
        f.writelines(";".join(r) + "\n" for r in rules)
    h = c["h_ns"] / 1e9
    tool = os.path.join(os.path.dirname(sys.executable), "fmucontainer")
    subprocess.run([tool, "-container", f"case.csv:{h!r}", "-no-auto-link", "-no-auto-input", "-no-auto-output"],
                   cwd=directory, check=True, capture_output=True)
    r = simulate_fmu(os.path.join(directory, "case.fmu"), stop_time=c["steps"] * h, output_interval=h,
                     output=[var for var, _, _ in outs])
    return result("ok", {var: [encode(r[var][k].item()) for k in range(1, c["steps"] + 1)] for var, _, _ in outs}, [])


# ---------------------------------------------------------------------------------------------

HOSTS = {"fmpy": fmpy_run, "libcosim": libcosim_run, "omsimulator": omsimulator_run, "container": container_run}


def compare(case, reference, other):
    """Differences between two hosts' runs of `case` (empty: the same bits)."""
    if other["status"].startswith("not run"):
        return []
    problems = [f"host: {loop}" for loop in other.get("loops", [])]
    c = CASES[case]
    for name, r in (("reference", reference), ("host", other)):
        if c["expect"] == "ok" and r["status"] != "ok":
            problems.append(f"{name}: {r['status']}")
        if c["expect"] in MESSAGES and not any(MESSAGES[case] in m for m in r["messages"]):
            problems.append(f"{name}: our message {MESSAGES[case]!r} not in its log {r['messages'][-3:]}")
    if c["expect"] == "discarded":
        # libcosim stops the run on it; OMSimulator logs "fmi2_doStep discarded" and goes on
        if other["status"] not in ("discarded", "ok"):
            problems.append(f"host: {other['status']}")
        # a host that reads the outputs after the discarded step reads those at the last time
        if other["outputs"].get("deflection") and other["outputs"] != reference["outputs"]:
            problems.append(f"outputs after the discard: {other['outputs']} vs {reference['outputs']}")
        # the host's log carries the time the step reached, as the FMU printed it
        reached = [re.search(r"reached at (\S+) s", m) for m in other["messages"]]
        reached = [float(m.group(1)).hex() for m in reached if m]
        want = float.fromhex(reference["last_successful_time"]).hex()
        if other["last_successful_time"] is not None:
            reached.append(other["last_successful_time"])
        if want not in reached:
            problems.append(f"last successful time {want} not in the host's {reached}")
        return problems
    if c["expect"] == "ok":
        for name, values in reference["outputs"].items():
            if other["outputs"].get(name) != values:
                problems.append(f"{name}: {other['outputs'].get(name)} vs {values}")
    return problems


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--hosts", default="fmpy,libcosim,container", help="hosts to run, the first the reference")
    p.add_argument("--cases", default=",".join(CASES))
    p.add_argument("--glass", default=GLASS)
    p.add_argument("--headform-fmu", default=None, help="a built Headform.fmu (default: built here with pythonfmu)")
    p.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    cases = a.cases.split(",")
    if a.worker:
        {"libcosim": libcosim_worker, "omsimulator": omsimulator_worker}[a.worker](cases[0], a.glass, a.headform_fmu)
        return 0
    headform = a.headform_fmu
    if headform is None and any(CASES[c]["headform"] for c in cases):
        headform = build_headform(tempfile.mkdtemp())
    hosts = a.hosts.split(",")
    failed = 0
    for case in cases:
        runs = {h: HOSTS[h](case, a.glass, headform) for h in hosts}
        ref = runs[hosts[0]]
        for h in hosts[1:]:
            problems = compare(case, ref, runs[h])
            failed += bool(problems)
            verdict = "; ".join(problems)[:2000] if problems else "-" if runs[h]["status"].startswith("not run") else "same bits"
            print(f"{case}: {hosts[0]} {ref['status']}, {h} {runs[h]['status']}: {verdict}", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
