"""Time limits of the tests, set so that no verdict depends on the machine's speed (a busy machine, load 15 on
2 cores, runs a child ~7x slower than an idle one)."""

#: s: the hard limit of a forked child that compiles kernels and plans: far above any need, so that only a hang
#: (a deadlock) reaches it
CHILD_HARD_LIMIT_S = 600.0
#: s: how far past its time limit a planner may return on a loaded machine (it checks the limit between
#: iterations; one iteration on a loaded core can take this long)
OVERRUN_S = 2.0
#: s: a time limit for a planner that stops by itself (at its first solution, a cost threshold): never reached
UNREACHED_LIMIT_S = 120.0
