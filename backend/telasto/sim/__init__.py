"""Simulation core: a resolved rig (``telasto.sim_contract``) -> Exudyn model -> results.

No HTTP, database, queue or design library here. Importing this package loads no Exudyn and no numba: the
modules that build a model get Exudyn from ``telasto.sim.engine`` (which selects its compiled module), the
compiled kernels load with the modules that use them.
"""
