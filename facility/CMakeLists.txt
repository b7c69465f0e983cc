# The facility: the only floor that knows both the simulator and the flight software. It composes them
# (FES), judges runs against their mission's pass criteria (FES and SVF alike) and benchmarks the whole.
add_subdirectory(verdict)
add_subdirectory(mission)
add_subdirectory(fes)
add_subdirectory(bench)
add_subdirectory(campaign)
add_subdirectory(line)      # the line emulator between the two SVF processes
