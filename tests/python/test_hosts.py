"""The packaged FMU in the co-simulation hosts our users have: libcosim (libcosimpy, DNV's engine
of the Open Simulation Platform) and an FMU container (fmucontainer) against fmpy, bit for bit,
through examples/host_checks.py (its cases and drivers; OMSimulator, which cannot be installed
here, runs the same checks by hand: docs/hosts.md). Each libcosim run is a subprocess: libcosim
aborts its process when an FMU refuses a start value, and logs to its own streams."""

import os
import sys

import pytest

from test_fmu import FMU, ROOT

sys.path.insert(0, os.path.join(ROOT, "examples"))
import host_checks  # noqa: E402


@pytest.fixture(scope="module")
def headform(tmp_path_factory):
    return host_checks.build_headform(str(tmp_path_factory.mktemp("headform")))


def runs(case, headform=None):
    """The case in fmpy and in libcosim; their differences (empty: the same bits)."""
    ref = host_checks.fmpy_run(case, FMU, headform)
    cosim = host_checks.libcosim_run(case, FMU, headform)
    return ref, cosim, host_checks.compare(case, ref, cosim)


def value(run, name, k=-1):
    """Output `name` after step k of a run (host_checks.encode's text: a Real in hex)."""
    text = run["outputs"][name][k]
    return float.fromhex(text) if "0x" in text else int(text)


def test_default_scene_in_libcosim_is_fmpy_bit_for_bit():
    """The default scene at r = 1 mm, 0.1 ms in steps of 1e-5 s: libcosim forms its times from
    integer nanoseconds, fmpy's simulate_fmu as k h; every output after every step the same
    bits, the impact under way (a contact force)."""
    ref, cosim, problems = runs("default")
    assert problems == [], problems
    assert max(value(ref, "contact_force", k) for k in range(10)) > 0


def test_a_costly_preset_starts_in_libcosim():
    """windshield_headform with its DE zone (de_zone = auto: 2.0e5 wall s per simulated s): fmi2ExitInitialization
    returns fmi2OK with the cost logged as a warning, both hosts run two steps, and they agree to
    the bit."""
    ref, cosim, problems = runs("costly")
    assert problems == [], problems
    for r in (ref, cosim):
        assert any("wall s per simulated s" in m and "more than 1e5" in m for m in r["messages"]), r["messages"]


def test_the_cracking_beam_is_the_same_in_every_host():
    """laminated_beam at draft in free mode, 0.1 ms in steps of 1e-5 s (the run of issue 25: peak
    force 4044.07 N in fmpy and OMSimulator, 3207.99 N in libcosim, 98 vs 99 broken bonds): the
    upper ply cracks at 77.7 us, and after it every output is still the same bits in both."""
    ref, cosim, problems = runs("beam_draft")
    assert problems == [], problems
    crack_time = value(ref, "crack_time")
    print(f"crack at {crack_time:.6e} s, peak force {max(value(ref, 'contact_force', k) for k in range(10)):.6f} N, "
          f"{value(ref, 'broken_bonds')} broken bonds")
    assert 0 < crack_time < 9e-5 and value(ref, "broken_bonds") > 0


def test_the_motion_mode_pair_with_a_pythonfmu_headform(headform):
    """The glass in motion mode coupled to the headform FMU (pythonfmu; a rigid 1 kg skull at
    3.13 m/s) by libcosim's fixed-step algorithm and by the same Jacobi coupling in fmpy: the
    same bits after every step, through the crack; the run loads the glass (no host sees an
    algebraic loop: no output of the glass declares an input)."""
    ref, cosim, problems = runs("motion_pair", headform)
    assert problems == [], problems
    assert value(ref, "crack") == 1 and value(ref, "broken_bonds") > 0


def test_an_unknown_scene_is_refused_with_our_message():
    """scene = 'no_such_scene': fmpy raises at fmi2SetString; libcosim aborts its (sub)process
    on the refusal; both logged our message naming the value and the known presets."""
    ref, cosim, problems = runs("unknown_scene")
    assert problems == [], problems
    assert ref["status"] == "refused in fmi2SetString" and cosim["status"] != "ok", (ref["status"], cosim["status"])


def test_a_step_cut_short_is_a_discard_at_the_same_time():
    """do_step_time_limit = 1e-300 s: the first step stops after its first internal step with
    fmi2Discard, logged under logStatusDiscard; libcosim reports the step not complete, and the
    time the FMU logged there is fmpy's fmi2LastSuccessfulTime to the bit."""
    ref, cosim, problems = runs("cut_short")
    assert problems == [], problems
    assert ref["status"] == cosim["status"] == "discarded"


@pytest.mark.parametrize("case", ["beam_draft", "motion_pair"])
def test_an_fmu_container_gives_the_same_bits(case, headform):
    """The cracking beam alone, and the motion-mode pair in the container's parallel (Jacobi)
    mode, packaged by fmucontainer and simulated by fmpy: the container's runtime forms the
    times it passes to the glass itself, and every output is fmpy's to the bit."""
    ref = host_checks.fmpy_run(case, FMU, headform)
    box = host_checks.container_run(case, FMU, headform)
    assert box["status"] == "ok"
    assert host_checks.compare(case, ref, box) == []
