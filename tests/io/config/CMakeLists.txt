# Tests of frlio_io (config).
