"""Full-vehicle planar model (type 2 hard road, type 3 soft snow): see docs/vehicle.md."""
