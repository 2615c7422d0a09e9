# Tests of frlio_output.
