"""Python side of Tractor4WS: run the FMUs with fmpy, find steady states, sweep cases.

    from t4ws import simulate_turn, steady_state
    result = simulate_turn(steering_wheel_deg=-250.0, speed=1.0, mode="fourWheel")
    print(steady_state(result))

Modules: ``paths`` (where the FMUs are, building them), ``simulate`` (one run),
``sweep`` (many runs, local processes or a Dask cluster), ``system`` (the tractor pulling
an implement, fmpy and libcosim masters), ``soils`` (the soil sets of systems/soils),
``ssp`` (the tractor + implement SSP archive), ``container`` (the tractor with its
implement as one FMU; docs/systems.md). Command lines, in ``t4ws.cli`` (``python -m t4ws
--help``): ``turn`` (the main job), ``wheel`` (wheel forces against slip), ``system``,
``sweep``, ``paper`` (the paper's sections 3.3-5), ``headland`` (a headland turn driven by the
Driver FMU, ``headland_turn``). Build and test tools (the FMU registry,
the platforms' binaries) are in ``t4ws.devtools``, apart from the library. Nothing here
needs POSIX (fcntl is imported only for a build's lock, where it exists).
"""
__all__ = ["simulate_turn", "steady_state", "steady_turn", "headland_turn"]


def __getattr__(name):
    """``from t4ws import simulate_turn`` loads t4ws.simulate (numpy, fmpy) on first use only,
    so that the build's generators import t4ws.model_description with the standard library;
    ``headland_turn`` is t4ws.headland's (docs/headland.md)."""
    if name == "headland_turn":
        from . import headland
        return headland.headland_turn
    if name in __all__:
        from . import simulate
        return getattr(simulate, name)
    raise AttributeError(f"module 't4ws' has no attribute {name!r}")
