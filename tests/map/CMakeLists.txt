# Tests of frlio_map.
