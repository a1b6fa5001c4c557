# Cross-module tests (pvpython, pvbatch, MPI, GUI)
