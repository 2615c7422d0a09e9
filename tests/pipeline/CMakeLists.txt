# Tests of frlio_pipeline.
