# Tests of frlio_core_input.
