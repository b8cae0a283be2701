"""The example pendulum (examples/fmu/pendulum) as a pythonfmu co-simulation FMU: one classical
RK4 step per communication step, the C FMU's operations in the same order (Python's math.sin is
the C library's sin), for tests/test_fmu_plant.py."""

import math

from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real


class pendulum_cs(Fmi2Slave):
    """theta' = omega, omega' = torque/J - (m g l / (2 J)) sin(theta) - (b/J) omega."""

    author = "slidemode tests"
    description = "pendulum, RK4 per step"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.theta = -1.0
        self.omega = 3.0
        self.torque = 0.0
        self.J = 1.1
        self.register_variable(Real("theta", causality=Fmi2Causality.output))
        self.register_variable(Real("omega", causality=Fmi2Causality.output))
        self.register_variable(Real("torque", causality=Fmi2Causality.input))
        self.register_variable(Real("J", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))

    def f(self, x):
        gc = 1.1 * 9.81 * 1.0 / (2.0 * self.J)
        # `+ 0.0`: the C FMU adds its disturbance input, 0 here.
        return (x[1], self.torque / self.J - gc * math.sin(x[0]) - 0.18 / self.J * x[1] + 0.0)

    def do_step(self, current_time, step_size):
        h = step_size
        x = (self.theta, self.omega)
        k1 = self.f(x)
        k2 = self.f((x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]))
        k3 = self.f((x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]))
        k4 = self.f((x[0] + h * k3[0], x[1] + h * k3[1]))
        self.theta = x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        self.omega = x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        return True
