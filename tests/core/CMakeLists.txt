# Tests of frlio_core.
