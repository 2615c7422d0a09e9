# Tests of frlio_dds.
