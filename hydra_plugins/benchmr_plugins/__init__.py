"""Hydra plugins of benchmr: the ``benchmr`` sweeper (resume, cheap start) and the ``sweep`` config group."""
