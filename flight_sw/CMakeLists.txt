add_subdirectory(guidance/optimal)
