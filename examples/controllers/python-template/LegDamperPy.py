"""LegDamperPy: the Python controller template (pythonfmu, FMI 2.0 Co-Simulation).

A decentralised law, each leg on its own, on the plant's own leg measurements (extra controller
inputs under the plant's output names ``leg_length_i`` (m) and ``leg_velocity_i`` (m/s)):

    F_i = -leg_kp * (leg_length_i - leg_nominal_length) - leg_kd * leg_velocity_i     (N)

a spring and a damper in parallel with each leg (relative motion, base to payload).

The outputs are computed in their getters from the inputs set last: the force at a
communication point t is the law applied to the measurements at t (direct feedthrough), which
is what the Rust controllers do at h = T. Computing them in ``do_step`` instead would give, at
t, the force of the measurements at t - h: a silent one-step delay (docs/controllers.md).

Build: ``python -m maglev_cosim pythonfmu LegDamperPy.py -d build/`` (pythonfmu build, then
the model description repaired: ModelStructure/InitialUnknowns, units of the interface names).
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

LEGS = range(1, 7)


class LegDamperPy(Fmi2Slave):
    author = "maglev-stewart project"
    description = ("Controller template (Python): a spring leg_kp and a damper leg_kd in "
                   "parallel with each leg, on the plant's leg_length_i / leg_velocity_i")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.leg_kp = 3000.0            # N/m
        self.leg_kd = 200.0             # N.s/m
        self.leg_nominal_length = 0.162  # m, the plant's leg length at the nominal pose
        self.force_limit = 100.0        # N per leg
        self.length = [self.leg_nominal_length] * 6
        self.velocity = [0.0] * 6
        for name, doc in [("leg_kp", "stiffness in parallel with each leg (N/m)"),
                          ("leg_kd", "damping in parallel with each leg (N.s/m)"),
                          ("leg_nominal_length", "leg length at the nominal pose (m)"),
                          ("force_limit", "actuator force limit per leg (N)")]:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable, description=doc))
        for i in LEGS:
            self.register_variable(Real(
                f"leg_length_{i}", causality=Fmi2Causality.input, start=self.leg_nominal_length,
                description=f"length of leg {i} (plant output, m)",
                getter=lambda i=i: self.length[i - 1],
                setter=lambda v, i=i: self._set(self.length, i, v)))
            self.register_variable(Real(
                f"leg_velocity_{i}", causality=Fmi2Causality.input, start=0.0,
                description=f"extension rate of leg {i} (plant output, m/s)",
                getter=lambda i=i: self.velocity[i - 1],
                setter=lambda v, i=i: self._set(self.velocity, i, v)))
        for i in LEGS:
            # The getter is the law: direct feedthrough, no state, no delay.
            self.register_variable(Real(
                f"leg_force_{i}", causality=Fmi2Causality.output,
                description=f"actuator force along leg {i}, positive extends it (N)",
                getter=lambda i=i: self.force(i)))

    @staticmethod
    def _set(values, i, v):
        values[i - 1] = v

    def force(self, i):
        f = (-self.leg_kp * (self.length[i - 1] - self.leg_nominal_length)
             - self.leg_kd * self.velocity[i - 1])
        return max(-self.force_limit, min(self.force_limit, f))

    def do_step(self, current_time, step_size):
        # Stateless: nothing to integrate. A law with state advances it here, from the inputs
        # held over [t, t + h), and keeps the outputs' getters a function of state and inputs.
        return True
