"""contacto: humanoid contact forces that satisfy Newton-Euler and friction at every instant.

    import contacto
    scenario = contacto.load_scenario("examples/hrp2_double_support.yaml", mu=0.5)
    result = contacto.solve(scenario)
    result.status, result.report["dense_check"], result.forces.shape   # (N, points, 3)
    result.write("out/run")              # the folder `contacto solve` writes
    contacto.check("out/run")["passed"]

Errors raise contacto.InputError (a ValueError: bad file, field or argument, with the CLI's
message) or contacto.NumericError (an ArithmeticError). See python/README.md.
"""
from ._contacto import (  # noqa: F401  (the compiled module, python/src/)
    ForceParametrization,
    InputError,
    Model,
    NumericError,
    Scenario,
    SolveResult,
    check,
    interval_minimum,
    load_scenario,
    solve,
)

__all__ = ["ForceParametrization", "InputError", "Model", "NumericError", "Scenario", "SolveResult", "check",
           "interval_minimum", "load_scenario", "solve"]
