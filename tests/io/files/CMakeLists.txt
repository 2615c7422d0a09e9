# Tests of frlio_io (files).
