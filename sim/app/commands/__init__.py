"""Sub-commands of ``quad``; each module exposes ``register(subparsers)``."""

from quadwbc.sim.app.commands import demo, plot, robots, sim, study, sweep, trajopt, view

__all__ = ["demo", "plot", "robots", "sim", "study", "sweep", "trajopt", "view"]
