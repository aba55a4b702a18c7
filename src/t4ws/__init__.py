"""Python side of Tractor4WS: run the FMUs with fmpy, find steady states, sweep cases.

    from t4ws import simulate_turn, steady_state
    result = simulate_turn(steering_wheel_deg=-250.0, speed=1.0, mode="fourWheel")
    print(steady_state(result))

Modules: ``paths`` (where the FMUs are, building them), ``simulate`` (one run),
``sweep`` (many runs, local processes or a Dask cluster), ``system`` (the tractor pulling
an implement, fmpy and libcosim masters), ``soils`` (the soil sets of systems/soils),
``ssp`` (the tractor + implement SSP archive), ``container`` (the tractor with its
implement as one FMU; docs/systems.md). Command lines (``python -m t4ws --help``):
``turn`` (the main job), ``wheel`` (wheel forces against slip), ``system``, ``sweep``,
``paper`` (the paper's sections 3.3-5), ``headland`` (a headland turn driven by the Driver FMU,
``headland_turn``).
"""
from .simulate import simulate_turn, steady_state, steady_turn


def headland_turn(*args, **kwargs):
    """A headland turn of the tractor with its implement, driven by the Driver FMU
    (t4ws.headland.headland_turn; docs/headland.md)."""
    from .headland import headland_turn as run
    return run(*args, **kwargs)


__all__ = ["simulate_turn", "steady_state", "steady_turn", "headland_turn"]
