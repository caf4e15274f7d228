"""Test FMU: reports what the host passed to it (communication points, step sizes, the
experiment's times, parameter values) and counts steps, to compare co-simulation engines."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

UNDEFINED = -1.0
"""``stop_time`` when ``fmi2SetupExperiment`` gave none, and the step outputs before a step."""


class IopProbe(Fmi2Slave):
    """Outputs after a step from t by h: ``t_comm`` = t, ``h_comm`` = h [s], ``u_seen`` = the
    input during that step, ``y`` = y0 + steps taken; ``p_out``, ``q_out`` echo the parameters;
    ``start_time`` and ``stop_time`` [s] are what fmi2SetupExperiment received."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.p = 1.0
        self.q = 2.0
        self.y0 = 0.0
        self.n0 = 0
        self.u = 0.0
        self.t_comm = UNDEFINED
        self.h_comm = UNDEFINED
        self.u_seen = UNDEFINED
        self.y = UNDEFINED
        self.p_out = UNDEFINED
        self.q_out = UNDEFINED
        self.start_time = UNDEFINED
        self.stop_time = UNDEFINED
        self.steps = 0
        for name in ("p", "q", "y0"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed))
        self.register_variable(Integer("n0", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed))
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        for name in ("t_comm", "h_comm", "u_seen", "y", "p_out", "q_out", "start_time",
                     "stop_time"):
            self.register_variable(Real(name, causality=Fmi2Causality.output))
        self.register_variable(Integer("steps", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete))

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self.start_time = start_time
        self.stop_time = UNDEFINED if stop_time is None else stop_time

    def exit_initialization_mode(self):
        self.y = self.y0
        self.steps = self.n0
        self.p_out = self.p
        self.q_out = self.q

    def do_step(self, current_time, step_size):
        self.t_comm = current_time
        self.h_comm = step_size
        self.u_seen = self.u
        self.y += 1.0
        self.steps += 1
        return True
