# Tests of frlio_io (bag).
