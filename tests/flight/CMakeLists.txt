# Tests of frlio_flight.
