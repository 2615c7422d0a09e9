# Tests of frlio_io (codec).
