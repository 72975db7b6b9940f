"""The 3D view of a full-vehicle run (types 2 and 3): the bodies' drawings in their local frames (``geometry``),
the chassis, skis and suspension parts (``parts``), the ground and its rut (``ground``) and the scene that moves
them (``scene``). Scene paths mirror the assembly (``/rear_suspension/springs``)."""
