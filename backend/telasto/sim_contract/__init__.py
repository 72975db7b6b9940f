"""The simulation's input and output contract: a leaf that imports neither Exudyn, numba nor ``telasto.sim``.

``rig.Type1Rig`` and ``vehicle_rig.VehicleRig`` are the resolved planar inputs (SI, telasto side view),
``settings.SimSettings`` says what to run, ``results`` holds what a run reports, ``pitch`` the sprocket radii of
a belt of rigid pitches. The design library resolves designs into these; ``telasto.sim`` builds a model from them.
A server without the simulation's solver (``telasto_jobs.interface``) can validate and store them.
"""
