"""A pedestrian headform as an FMU of its own (pythonfmu): the partner of the glass FMU in motion
mode. Build it with `pythonfmu build -f examples/headform/headform.py -d target/fmu`.

The adult headform of UN GTR No. 9 / ECE R127 / EEVC WG17: a 165 mm sphere of 4.5 kg, an
aluminium skull under a vinyl skin. Here the skull is a rigid mass m moving along y (its
accelerometer reads the force through the skin over m) and the skin a massless nonlinear spring
between the skull and the contact surface, F = k d^n for the compression d >= 0 (n = 1.5: Hertz's
law of a sphere pressed on a flat).

The skin's stiffness k (N/m^n) is calibrated, in closed form, to the certification drop of GTR
No. 9 (and ECE R127 Annex 6): dropped from 376 mm on a rigid steel plate, the adult headform's
peak resultant acceleration must lie in 225-275 g. A mass m at v = sqrt(2 g h) on F = k d^n
stops at d_max = (n + 1) (m v^2 / 2) / F_max; asking F_max = m a_peak with the corridor's middle,
a_peak = 250 g, gives k = F_max / d_max^n (4.79e7 N/m^1.5, d_max = 3.76 mm at the defaults).
Two couplings, by `glass_input_mode` (the glass FMU's `input_mode` it pairs with):

* 2, motion: the glass FMU takes the surface's position and velocity and returns its force.
  Inputs: `contact_force` (N, the glass FMU's `mean_contact_force`: the y-force of the glass on
  the headform over the step, positive pushes it up). Outputs: `surface_position`,
  `surface_velocity` (the glass FMU's `impactor_position` and `impactor_velocity`). Within a
  step the input force is held: the skull's velocity is kicked by F h / m and its position drifts
  by the new velocity (symplectic Euler). The surface sits d(F) above the skull. Use it with
  `skin_exponent = 0`, a rigid skin (the surface is the skull): the glass FMU's own rigid sphere
  in free mode, the reference the coupling converges to. With a compliant skin this coupling is
  an algebraic loop (the surface's position depends on the force, the force on the position
  through the glass's contact penalty, some 1e9 N/m against the skin's 1e6-1e7 N/m) whose
  explicit iteration diverges: the glass FMU stops with a non-finite state after a few steps.
* 1, force: the skin is the contact spring. Input: `glass_deflection` (m, the glass FMU's
  `deflection` with its probe at the impact point on the top surface). Output: `skin_force` (N,
  the mean y-force of the skin on the glass over the step, negative = down: the glass FMU's
  `impactor_force`). Within a step the glass's surface is held and the skull integrated in 8
  substeps under F = k max(0, w - y)^n, w the glass's deflection and y the skull's displacement
  (both from the start, when the skin touches the glass). Needs `skin_exponent > 0`.

Outputs in both: `skull_position`, `skull_velocity` (m/s), `skull_acceleration` (m/s^2, its
accelerometer: the skin's force over m; in force mode at the step's end), `skin_compression`
(m).
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

G = 9.80665


def certified_skin_stiffness(mass, exponent, drop_height=0.376, peak_g=250.0):
    """k (N/m^n) for which a headform of `mass` (kg) dropped from `drop_height` (m) on a rigid
    plate peaks at `peak_g` g: energy m g h = k d^(n + 1) / (n + 1), peak force k d^n."""
    energy = mass * G * drop_height
    peak = mass * peak_g * G
    d_max = (exponent + 1.0) * energy / peak
    return peak / d_max**exponent


class Headform(Fmi2Slave):
    author = "LaminatedGlass"
    description = "Adult pedestrian headform (GTR 9): rigid skull, vinyl skin as F = k d^n calibrated to the 376 mm certification drop"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.mass = 4.5
        self.initial_velocity = -11.1
        self.skin_exponent = 1.5
        # 0: the stiffness of the certification drop for the mass and exponent
        self.skin_stiffness = 0.0
        self.glass_input_mode = 2
        self.contact_force = 0.0
        self.glass_deflection = 0.0
        self.skin_force = 0.0
        self.surface_position = 0.0
        self.surface_velocity = self.initial_velocity
        self.skull_position = 0.0
        self.skull_velocity = self.initial_velocity
        self.skull_acceleration = 0.0
        self.skin_compression = 0.0
        fixed = Fmi2Variability.fixed
        param = Fmi2Causality.parameter
        self.register_variable(Real("mass", causality=param, variability=fixed, description="skull mass, kg (GTR 9 adult: 4.5)"))
        self.register_variable(Real("initial_velocity", causality=param, variability=fixed, setter=self._set_initial_velocity, description="y-velocity at t = 0, m/s (negative = toward the glass; 11.1 m/s = 40 km/h)"))
        self.register_variable(Real("skin_exponent", causality=param, variability=fixed, description="n of the skin's F = k d^n (1.5: Hertz); 0: rigid skin"))
        self.register_variable(Real("skin_stiffness", causality=param, variability=fixed, description="k of F = k d^n, N/m^n; 0: calibrated to the GTR 9 certification drop (376 mm, 250 g)"))
        self.register_variable(Integer("glass_input_mode", causality=param, variability=fixed, description="the glass FMU's input_mode this headform pairs with: 2 motion (inputs contact_force, outputs surface_*), 1 force (input glass_deflection, output skin_force)"))
        self.register_variable(Real("contact_force", causality=Fmi2Causality.input, description="motion mode: mean y-force of the glass on the headform over the step, N (positive pushes it up)"))
        self.register_variable(Real("glass_deflection", causality=Fmi2Causality.input, description="force mode: y-displacement of the glass's top surface at the impact point, m"))
        for name, desc in [
            ("surface_position", "y-displacement of the skin's contact surface from its start, m"),
            ("surface_velocity", "y-velocity of the contact surface, m/s"),
            ("skull_position", "y-displacement of the skull, m"),
            ("skull_velocity", "y-velocity of the skull, m/s"),
            ("skull_acceleration", "y-acceleration of the skull (its accelerometer), m/s^2"),
            ("skin_compression", "compression d of the skin, m"),
            ("skin_force", "force mode: mean y-force of the skin on the glass over the step, N (negative = down)"),
        ]:
            self.register_variable(Real(name, causality=Fmi2Causality.output, description=desc))

    def _set_initial_velocity(self, v):
        # the outputs a host reads in initialisation mode follow the parameter: OMSimulator passes
        # them to the glass before fmi2ExitInitializationMode, libcosim after it
        self.initial_velocity = v
        self.skull_velocity = self.surface_velocity = v

    def exit_initialization_mode(self):
        if not (self.mass > 0 and math.isfinite(self.mass)):
            raise ValueError(f"mass = {self.mass} kg must be positive")
        if not (self.skin_exponent >= 0 and math.isfinite(self.skin_exponent)):
            raise ValueError(f"skin_exponent = {self.skin_exponent} must be >= 0 (0: rigid)")
        if self.glass_input_mode not in (1, 2):
            raise ValueError(f"glass_input_mode = {self.glass_input_mode} must be 1 (force) or 2 (motion)")
        if self.glass_input_mode == 1 and self.skin_exponent == 0:
            raise ValueError("glass_input_mode = 1 (force) needs a compliant skin: skin_exponent > 0")
        if self.skin_exponent > 0 and self.skin_stiffness <= 0:
            self.skin_stiffness = certified_skin_stiffness(self.mass, self.skin_exponent)
        self.skull_velocity = self.surface_velocity = self.initial_velocity
        self._previous_compression = 0.0

    def _compression(self, force):
        if self.skin_exponent == 0 or force <= 0:
            return 0.0
        return (force / self.skin_stiffness) ** (1.0 / self.skin_exponent)

    SUBSTEPS = 8

    def do_step(self, current_time, step_size):
        if self.glass_input_mode == 1:
            return self._force_step(step_size)
        f = self.contact_force
        self.skull_acceleration = f / self.mass
        self.skull_velocity += self.skull_acceleration * step_size
        self.skull_position += self.skull_velocity * step_size
        d = self._compression(f)
        # the surface sits d above the skull; its velocity the skull's plus the skin's rate
        self.skin_compression = d
        self.surface_position = self.skull_position + d
        self.surface_velocity = self.skull_velocity + (d - self._previous_compression) / step_size
        self._previous_compression = d
        return True

    def _force_step(self, step_size):
        dt = step_size / self.SUBSTEPS
        impulse = 0.0
        for _ in range(self.SUBSTEPS):
            d = max(0.0, self.glass_deflection - self.skull_position)
            f = self.skin_stiffness * d**self.skin_exponent
            self.skull_velocity += f / self.mass * dt
            self.skull_position += self.skull_velocity * dt
            impulse += f * dt
        d = max(0.0, self.glass_deflection - self.skull_position)
        self.skin_compression = d
        self.skull_acceleration = self.skin_stiffness * d**self.skin_exponent / self.mass
        self.skin_force = -impulse / step_size
        self.surface_position = self.skull_position + d
        self.surface_velocity = self.skull_velocity
        return True
