# Parameter loaders (vehicle, mission): see docs/vehicle_sim.md
