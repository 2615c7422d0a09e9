# Tests of frlio_sim.
