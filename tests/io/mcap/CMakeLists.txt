# Tests of frlio_io (mcap).
