"""LegDamperPy: the Python controller template (pythonfmu, FMI 2.0 Co-Simulation).

The Rust template's law, in Python: each leg on its own, a spring and a damper from its top
joint to inertial space, along the leg (N, positive extends the leg):

    F_i = clamp(-leg_kp * (H_p^T pose)_i - leg_kd * (H_p^T velocity)_i, +-force_limit)

``pose`` and ``velocity`` are the plant's outputs ``payload_x ... payload_rz`` (m, rad) and
``payload_vx ... payload_wz`` (m/s, rad/s), taken under the plant's names. H_p = [tau_i; p_i x
tau_i] is the leg geometry at the nominal pose, computed here from the plant's geometry
parameters under the plant's names (so the plant's parameter set feeds this FMU too); the plant
exposes the same matrix as ``nominal_h_p_r_c`` (docs/interface.md).

The outputs are computed in their getters from the inputs set last: the force at a
communication point t is the law applied to the measurements at t (direct feedthrough), as the
Rust controllers do at h = T. Computing them in ``do_step`` instead would give, at t, the force
of the measurements at t - h: a silent one-step delay (docs/controllers.md).

Build: ``python -m maglev_cosim pythonfmu LegDamperPy.py -d build/`` (pythonfmu build, then
the model description repaired: ModelStructure/InitialUnknowns, units).
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

POSE = ["payload_x", "payload_y", "payload_z", "payload_rx", "payload_ry", "payload_rz"]
VELOCITY = ["payload_vx", "payload_vy", "payload_vz", "payload_wx", "payload_wy", "payload_wz"]
#: (name, default, unit): the plant's geometry parameters the law needs (docs/parameters.md).
GEOMETRY = [("base_joint_radius", 0.165, "m"), ("top_joint_radius", 0.165, "m"),
            ("base_pair_half_angle", 0.08067635827175917, "rad"),
            ("top_pair_half_angle", 0.08067635827175917, "rad"),
            ("height", 0.079, "m"), ("com_height", 0.0, "m")]


def nominal_h_p(g):
    """H_p at the nominal pose, columns [tau_i; p_i x tau_i] (the plant's leg layout)."""
    cols = []
    for leg in range(6):
        k = leg // 2
        a = 2 * math.pi / 3 * k
        gb, gp = g["base_pair_half_angle"], g["top_pair_half_angle"]
        ab, ap = ((a + gb, a + math.pi / 3 - gp) if leg % 2 == 0
                  else (a + 2 * math.pi / 3 - gb, a + math.pi / 3 + gp))
        b = (g["base_joint_radius"] * math.cos(ab), g["base_joint_radius"] * math.sin(ab), 0.0)
        p = (g["top_joint_radius"] * math.cos(ap), g["top_joint_radius"] * math.sin(ap), -g["com_height"])
        com_z = g["height"] + g["com_height"]
        lv = (p[0] - b[0], p[1] - b[1], com_z + p[2] - b[2])
        n = math.sqrt(sum(x * x for x in lv))
        t = tuple(x / n for x in lv)
        cols.append(t + (p[1] * t[2] - p[2] * t[1], p[2] * t[0] - p[0] * t[2], p[0] * t[1] - p[1] * t[0]))
    return cols


class LegDamperPy(Fmi2Slave):
    author = "maglev-stewart project"
    description = ("Controller template (Python): a spring leg_kp and a damper leg_kd from each "
                   "top joint to inertial space, along its leg")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.leg_kp = 3000.0
        self.leg_kd = 200.0
        self.force_limit = 100.0
        self.geometry = {n: d for n, d, _ in GEOMETRY}
        self.inputs = {n: 0.0 for n in POSE + VELOCITY}
        self._h_p = None  # computed on first use, after the parameters are set
        for name, doc in [("leg_kp", "stiffness from each top joint to inertial space (N/m)"),
                          ("leg_kd", "damping from each top joint to inertial space (N.s/m)"),
                          ("force_limit", "actuator force limit per leg (N)")]:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable, description=doc))
        for name, _, unit in GEOMETRY:
            self.register_variable(Real(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=f"plant geometry, as the plant's parameter of this name ({unit})",
                getter=lambda n=name: self.geometry[n],
                setter=lambda v, n=name: self.geometry.__setitem__(n, v)))
        for name in POSE + VELOCITY:
            self.register_variable(Real(
                name, causality=Fmi2Causality.input, start=0.0,
                description="measured payload pose / velocity (plant output)",
                getter=lambda n=name: self.inputs[n],
                setter=lambda v, n=name: self.inputs.__setitem__(n, v)))
        for i in range(6):
            # The getter is the law: direct feedthrough, no state, no delay.
            self.register_variable(Real(
                f"leg_force_{i + 1}", causality=Fmi2Causality.output,
                description=f"actuator force along leg {i + 1}, positive extends it (N)",
                getter=lambda i=i: self.force(i)))

    def force(self, i):
        if self._h_p is None:
            self._h_p = nominal_h_p(self.geometry)
        col = self._h_p[i]
        delta = sum(c * self.inputs[n] for c, n in zip(col, POSE))
        rate = sum(c * self.inputs[n] for c, n in zip(col, VELOCITY))
        f = -self.leg_kp * delta - self.leg_kd * rate
        return max(-self.force_limit, min(self.force_limit, f))

    def exit_initialization_mode(self):
        self._h_p = nominal_h_p(self.geometry)  # the geometry is fixed from here on

    def do_step(self, current_time, step_size):
        # Stateless: nothing to integrate. A law with state advances it here, from the inputs
        # held over [t, t + h), and keeps the outputs' getters a function of state and inputs.
        return True
