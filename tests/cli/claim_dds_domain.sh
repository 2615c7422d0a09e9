# Sourced by the DDS shell tests: claims a DDS domain of this script's own in 201..232 with a lock
# file (the gtests claim 1..200 the same way, tests/dds/test_domain.hpp), held until the script
# exits, so parallel ctest processes never cross-talk. Sets $domain; returns 1 if none is free.
domain=""
for d in $(seq $(( 201 + $$ % 32 )) 232) $(seq 201 232); do
  exec {lock_fd}> "/tmp/frlio_dds_domain_$d.lock"
  if flock -n "$lock_fd"; then domain=$d; break; fi
  exec {lock_fd}>&-
done
[ -n "$domain" ]
