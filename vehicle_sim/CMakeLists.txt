# vehicle_sim: see docs/architecture.md
