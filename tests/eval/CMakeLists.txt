# Tests of frlio_eval.
