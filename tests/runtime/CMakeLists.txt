# Tests of frlio_runtime.
