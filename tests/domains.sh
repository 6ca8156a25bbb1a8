#!/bin/sh
# The DDS domain allocator of the tests and tool scripts (the table: tests/domains.txt).
#   tests/domains.sh           every owner's range, one "OWNER FIRST COUNT" line each
#   tests/domains.sh OWNER     the first domain of OWNER's range
# ILM_DOMAINS_TABLE names another table (the allocator's own test). Fails with the line at fault
# on a malformed line, an owner listed twice, or a range past domain 232.
table="${ILM_DOMAINS_TABLE:-$(dirname "$0")/domains.txt}"
exec awk -v owner="${1:-}" -v table="$table" '
  function fail(message) { print table ":" NR ": " message > "/dev/stderr"; failed = 1; exit 2 }
  BEGIN { first = 100; last_domain = 232 }
  /^[[:space:]]*(#|$)/ { next }
  {
    if (NF != 2 || $2 !~ /^[1-9][0-9]*$/) fail("expected OWNER COUNT, got: " $0)
    if ($1 in seen) fail($1 " is listed twice (first on line " seen[$1] ")")
    seen[$1] = NR
    if (first + $2 - 1 > last_domain) fail($1 ": domains " first "-" first + $2 - 1 " go past " last_domain)
    if (owner == "") print $1, first, $2
    else if ($1 == owner) found = first
    first += $2
  }
  END {
    if (failed) exit 2
    if (owner != "" && found == "") { print table ": no domains for " owner > "/dev/stderr"; exit 2 }
    if (owner != "") print found
  }' "$table"
