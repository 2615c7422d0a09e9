# Tests of frlio_io.
