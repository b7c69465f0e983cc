# Cross-module tests (closed-loop missions, check cases, equivalence, soak, fuzz).
