# Linear simulation (linear/linsim.c, issue 6): generalized-alpha / trapezoid with one sparse LU,
# and the modal exponential integrator, on synthetic systems with known answers; prints the
# wall time of 5 s at 10 kHz for n ~ 20000 (never asserted).
rotyre_add_test(test_linsim SOURCES test_linsim.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base)
