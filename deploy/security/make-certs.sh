#!/usr/bin/env bash
# make-certs.sh: the DDS-Security files of one team (docs/team-and-security.md).
#
#   make-certs.sh TEAM.yaml [--out DIR] [--force] [--not-before YYYYMMDDHHMMSS] [--not-after YYYYMMDDHHMMSS]
#
# TEAM.yaml lists the team, its domain id range, a validity in days and the members (see
# team.example.yaml). DIR defaults to deploy/security/generated/<team>/ and receives:
#   ca_cert.pem, ca_key.pem            team CA (ECDSA P-256, self-signed, 10 years or validity_days if
#                                      longer); it is both the identity CA and the permissions CA
#   <name>_cert.pem, <name>_key.pem    per member, subject CN=<name>,O=<team>, signed by the team CA
#   governance_team.xml/.smime         authentication required; team/* topics access controlled and
#                                      encrypted; every other topic open (robot-local traffic stays
#                                      plain and cheap: what encrypting everything costs is in
#                                      docs/performance.md)
#   governance_all.xml/.smime          every topic access controlled and encrypted, discovery and
#                                      liveliness protected
#   permissions_<name>.xml/.smime      grants for governance_team (team/pose only)
#   permissions_<name>.all.xml/.smime  grants for governance_all (member names cannot contain '.', so
#                                      the two never collide)
# ilm::dds::security_files_for() (common/dds/include/ilm/dds/security.hpp) knows this layout.
#
# Grants (least privilege; every grant is limited to the domain range and the partition
# "team_<team>", so endpoints of team topics must use that partition, and under governance_all the
# robot-local endpoints too; an endpoint in the default "" partition is denied):
#   robot,  team variant: publish + subscribe team/pose (its own pose out, teammates' in).
#   laptop, team variant: subscribe team/pose only: a bench laptop watches the team but is not a
#           player, so it must never inject a teammate pose.
#   robot,  all variant:  additionally publish + subscribe detections, camera_detections, landmarks,
#           odometry, pose_estimate, fused_state, health, sim/ground_truth, game_state (every
#           process of the pipeline runs on the robot, ilm-monitor and ilm-gamecontroller included,
#           and ilm-sim stands in for vision and odometry), and
#           subscribe control. Robots do not publish control: only operator tools (ilm-ctl) set
#           poses or swap solvers, and those run on a laptop; a robot with a stolen key then cannot
#           relocalize its teammates.
#   laptop, all variant:  subscribe team/pose and every robot-local topic (monitoring) and publish
#           control, pose_estimate and health: a laptop may run the offboard solver
#           (config/deploy/laptop.yaml), but never forges sensor data or fused states.
#
# Validity and rerunning:
#   * Permissions are valid from now to now + validity_days, in UTC (the DDS-Security spec). Fast
#     DDS 2.9 reads these times with mktime, i.e. as local time: run the robots in UTC (Debian's
#     default), or the window shifts by the zone offset. --not-before/--not-after override the
#     window (UTC, YYYYMMDDHHMMSS), e.g. to make an expired file for a test. Permissions and
#     certificates start "now": a robot whose clock runs behind the laptop's rejects them until
#     its clock catches up, so keep the clocks synchronised.
#   * An existing CA and existing member keys are kept, so deployed robots stay valid; a member
#     certificate is (re)issued when missing, not verifying against the CA (e.g. expired), with
#     another subject or not matching its key. Governance and permissions are regenerated on every
#     run. --force regenerates the CA, every key and every certificate.
#   * Removing a member from the YAML does not revoke it: its certificate and signed permissions
#     stay valid until they expire. Rotate the CA (--force) and redeploy to lock a member out.
# Private keys (*_key.pem) must never be committed: deploy/security/.gitignore ignores them.
set -euo pipefail

SCRIPT_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PROG="make-certs.sh"

die() {
  echo "$PROG: $*" >&2
  exit 1
}

USAGE="make-certs.sh TEAM.yaml [--out DIR] [--force] [--not-before YYYYMMDDHHMMSS] [--not-after YYYYMMDDHHMMSS]"
usage() { echo "usage: $USAGE"; }

# --- command line ----------------------------------------------------------------------------------
TEAM_FILE=""
OUT_DIR=""
FORCE=0
NOT_BEFORE=""
NOT_AFTER=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) [ $# -ge 2 ] || die "--out needs a directory"; OUT_DIR="$2"; shift 2 ;;
    --force) FORCE=1; shift ;;
    --not-before) [ $# -ge 2 ] || die "--not-before needs YYYYMMDDHHMMSS"; NOT_BEFORE="$2"; shift 2 ;;
    --not-after) [ $# -ge 2 ] || die "--not-after needs YYYYMMDDHHMMSS"; NOT_AFTER="$2"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option '$1' ($(usage))" ;;
    *) [ -z "$TEAM_FILE" ] || die "only one team file, got '$TEAM_FILE' and '$1'"; TEAM_FILE="$1"; shift ;;
  esac
done
[ -n "$TEAM_FILE" ] || die "no team file ($(usage))"
[ -f "$TEAM_FILE" ] || die "$TEAM_FILE: no such file"
[ -r "$TEAM_FILE" ] || die "$TEAM_FILE: not readable"
command -v openssl >/dev/null || die "openssl not found (deploy/setup.sh installs it)"
command -v python3 >/dev/null || die "python3 not found (deploy/setup.sh installs it)"
python3 -c 'import yaml' 2>/dev/null || die "python3 has no PyYAML (deploy/setup.sh installs python3-yaml)"

# --- team file and validity window -----------------------------------------------------------------
# Python validates the YAML and prints shell-safe lines: every value is checked against a strict
# pattern first, so the shell never sees anything that needs quoting. Times are UTC.
PARSED="$(python3 - "$TEAM_FILE" "$NOT_BEFORE" "$NOT_AFTER" <<'EOF'
import datetime, re, sys, yaml

path, not_before, not_after = sys.argv[1], sys.argv[2], sys.argv[3]
def die(message):
    sys.exit(f"make-certs.sh: {message}")
def fail(key, reason):
    die(f"{path}: key '{key}': {reason}")

try:
    with open(path) as f:
        doc = yaml.safe_load(f)
except yaml.YAMLError as e:
    die(f"{path}: not valid YAML: {e}")
if not isinstance(doc, dict):
    die(f"{path}: expected a mapping with keys team, domain_ids, validity_days, members")
for key in doc:
    if key not in ("team", "domain_ids", "validity_days", "members"):
        fail(key, "unknown key (expected team, domain_ids, validity_days, members)")
for key in ("team", "domain_ids", "validity_days", "members"):
    if key not in doc:
        fail(key, "missing")

NAME = re.compile(r"^[A-Za-z0-9_-]{1,32}$")   # robot_id is string<32>; no RFC 2253 escaping needed
team = doc["team"]
if not isinstance(team, str) or not NAME.match(team):
    fail("team", f"{team!r} must be 1-32 characters of A-Z a-z 0-9 _ -")

ids = doc["domain_ids"]
if (not isinstance(ids, list) or len(ids) != 2 or not all(type(i) is int for i in ids)
        or not 0 <= ids[0] <= ids[1] <= 232):
    fail("domain_ids", f"{ids!r} must be [min, max] with 0 <= min <= max <= 232")

days = doc["validity_days"]
if type(days) is not int or not 1 <= days <= 36500:
    fail("validity_days", f"{days!r} must be a whole number of days, 1..36500")

members = doc["members"]
if not isinstance(members, list) or not members:
    fail("members", "must be a non-empty list of {name, kind}")
seen = set()
lines = []
for i, m in enumerate(members):
    key = f"members[{i}]"
    if not isinstance(m, dict) or set(m) != {"name", "kind"}:
        fail(key, f"{m!r} must be a mapping with exactly the keys name and kind")
    name, kind = m["name"], m["kind"]
    if not isinstance(name, str) or not NAME.match(name):
        fail(key + ".name", f"{name!r} must be 1-32 characters of A-Z a-z 0-9 _ -")
    if name == "ca":
        fail(key + ".name", "'ca' is reserved for the team CA's files")
    if name in seen:
        fail(key + ".name", f"duplicate member name {name!r}")
    if kind not in ("robot", "laptop"):
        fail(key + ".kind", f"{kind!r} is not one of robot, laptop")
    seen.add(name)
    lines.append(f"member {name} {kind}")

def stamp(arg, option, default):
    if not arg:
        return default
    try:
        return datetime.datetime.strptime(arg, "%Y%m%d%H%M%S")
    except ValueError:
        die(f"{option} {arg!r}: expected YYYYMMDDHHMMSS (UTC)")
now = datetime.datetime.now(datetime.timezone.utc).replace(tzinfo=None, microsecond=0)
begin = stamp(not_before, "--not-before", now)
end = stamp(not_after, "--not-after", begin + datetime.timedelta(days=days))
if end <= begin:
    die(f"permissions validity: not_after {end} is not after not_before {begin}")

print(f"team {team}")
print(f"domains {ids[0]} {ids[1]}")
print(f"days {days}")
print(f"not_before {begin:%Y-%m-%dT%H:%M:%S}")
print(f"not_after {end:%Y-%m-%dT%H:%M:%S}")
print("\n".join(lines))
EOF
)" || exit 1

TEAM="" DOMAIN_MIN="" DOMAIN_MAX="" DAYS="" VALID_FROM="" VALID_UNTIL=""
MEMBERS=()
KINDS=()
while read -r key a b; do
  case "$key" in
    team) TEAM="$a" ;;
    domains) DOMAIN_MIN="$a"; DOMAIN_MAX="$b" ;;
    days) DAYS="$a" ;;
    not_before) VALID_FROM="$a" ;;
    not_after) VALID_UNTIL="$a" ;;
    member) MEMBERS+=("$a"); KINDS+=("$b") ;;
  esac
done <<<"$PARSED"
PARTITION="team_$TEAM"
CA_DAYS=$((DAYS > 3650 ? DAYS : 3650))
[ -n "$OUT_DIR" ] || OUT_DIR="$SCRIPT_DIR/generated/$TEAM"

umask 077 # keys readable by their owner only; the other files are public anyway
mkdir -p "$OUT_DIR" || die "$OUT_DIR: cannot create the output directory"
OUT_DIR="$(cd "$OUT_DIR" && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# An own openssl config, so that the machine's openssl.cnf adds no surprise extensions. The CA's
# keyUsage includes digitalSignature because the CA itself signs governance and permissions
# (OpenSSL's S/MIME signer check rejects a key usage without it).
cat >"$WORK/openssl.cnf" <<'EOF'
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ member_ext ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

quiet() { # runs openssl (or any command) and shows its output only when it fails
  local log="$WORK/cmd.log"
  "$@" >"$log" 2>&1 || { cat "$log" >&2; die "failed: $*"; }
}

new_key() { quiet openssl ecparam -name prime256v1 -genkey -noout -out "$1"; }

# --- team CA ---------------------------------------------------------------------------------------
CA_CERT="$OUT_DIR/ca_cert.pem"
CA_KEY="$OUT_DIR/ca_key.pem"
if [ "$FORCE" -eq 1 ]; then
  rm -f "$CA_CERT" "$CA_KEY"
fi
if [ -f "$CA_CERT" ] && [ -f "$CA_KEY" ]; then
  echo "$PROG: keeping the team CA $CA_CERT"
elif [ -f "$CA_CERT" ] || [ -f "$CA_KEY" ]; then
  die "$OUT_DIR: only one of ca_cert.pem and ca_key.pem exists; restore the other or rerun with --force"
else
  echo "$PROG: creating the team CA $CA_CERT"
  new_key "$CA_KEY"
  quiet openssl req -new -x509 -sha256 -key "$CA_KEY" -subj "/O=$TEAM/CN=$TEAM team CA" -days "$CA_DAYS" \
    -config "$WORK/openssl.cnf" -extensions ca_ext -out "$CA_CERT"
fi

# --- member identities -----------------------------------------------------------------------------
subject_of() { openssl x509 -in "$1" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'; }

cert_usable() { # <cert> <key> <name>: keep this certificate?
  [ -f "$1" ] || return 1
  openssl verify -CAfile "$CA_CERT" "$1" >/dev/null 2>&1 || return 1
  [ "$(subject_of "$1")" = "CN=$3,O=$TEAM" ] || return 1
  [ "$(openssl x509 -in "$1" -noout -pubkey)" = "$(openssl pkey -in "$2" -pubout)" ]
}

issue_cert() { # <name> <key> <cert>
  quiet openssl req -new -sha256 -key "$2" -subj "/O=$TEAM/CN=$1" -config "$WORK/openssl.cnf" -out "$WORK/$1.csr"
  quiet openssl x509 -req -sha256 -in "$WORK/$1.csr" -CA "$CA_CERT" -CAkey "$CA_KEY" \
    -set_serial "0x$(openssl rand -hex 16)" -days "$DAYS" -extfile "$WORK/openssl.cnf" -extensions member_ext \
    -out "$3"
}

for name in "${MEMBERS[@]}"; do
  key="$OUT_DIR/${name}_key.pem"
  cert="$OUT_DIR/${name}_cert.pem"
  if [ "$FORCE" -eq 1 ] || [ ! -f "$key" ]; then
    new_key "$key"
    rm -f "$cert"
  fi
  if cert_usable "$cert" "$key" "$name"; then
    echo "$PROG: keeping $name's key and certificate"
  else
    echo "$PROG: issuing $cert"
    issue_cert "$name" "$key" "$cert"
  fi
done

# --- governance ------------------------------------------------------------------------------------
xml_header() { # <schema>
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by deploy/security/make-certs.sh for team $TEAM: edit the team file and rerun. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/$1">
EOF
}

topic_rule() { # <expression> <protected: true|false>: Fast DDS wants the elements in this order
  local on="$2" kind=NONE
  [ "$on" = true ] && kind=ENCRYPT
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>$3</enable_discovery_protection>
          <enable_liveliness_protection>$3</enable_liveliness_protection>
          <enable_read_access_control>$on</enable_read_access_control>
          <enable_write_access_control>$on</enable_write_access_control>
          <metadata_protection_kind>$kind</metadata_protection_kind>
          <data_protection_kind>$kind</data_protection_kind>
        </topic_rule>
EOF
}

governance() { # <discovery/liveliness protection: NONE|ENCRYPT> <topic rules...>
  xml_header omg_shared_ca_governance.xsd
  cat <<EOF
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$1</discovery_protection_kind>
      <liveliness_protection_kind>$1</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
$2
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# The first matching rule applies: team/* is protected, "*" catches the rest.
governance NONE "$(topic_rule 'team/*' true false)
$(topic_rule '*' false false)" >"$OUT_DIR/governance_team.xml"
governance ENCRYPT "$(topic_rule '*' true true)" >"$OUT_DIR/governance_all.xml"

# --- permissions -----------------------------------------------------------------------------------
LOCAL_TOPICS=(detections camera_detections landmarks odometry pose_estimate fused_state health sim/ground_truth game_state)

criteria() { # <publish|subscribe> <topics...>: nothing when there are no topics
  local what="$1"
  shift
  [ $# -gt 0 ] || return 0
  echo "        <$what>"
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
  echo "          <partitions><partition>$PARTITION</partition></partitions>"
  echo "        </$what>"
}

grants() { # <name> <kind> <team|all>: the publish and subscribe elements of the member's allow rule
  local pub=() sub=(team/pose)
  [ "$2" = robot ] && pub+=(team/pose)
  if [ "$3" = all ]; then
    sub+=("${LOCAL_TOPICS[@]}" control)
    # A laptop may run the offboard (primary) solver of config/deploy/laptop.yaml: its estimates
    # and its solver's health, besides the operator's control.
    if [ "$2" = robot ]; then pub+=("${LOCAL_TOPICS[@]}"); else pub+=(control pose_estimate health); fi
  fi
  criteria publish ${pub[@]+"${pub[@]}"}
  criteria subscribe "${sub[@]}"
}

permissions() { # <name> <kind> <team|all>
  xml_header omg_shared_ca_permissions.xsd
  cat <<EOF
  <permissions>
    <grant name="${1}_$3">
      <subject_name>CN=$1,O=$TEAM</subject_name>
      <validity>
        <not_before>$VALID_FROM</not_before>
        <not_after>$VALID_UNTIL</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range></domains>
$(grants "$1" "$2" "$3")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

for i in "${!MEMBERS[@]}"; do
  permissions "${MEMBERS[$i]}" "${KINDS[$i]}" team >"$OUT_DIR/permissions_${MEMBERS[$i]}.xml"
  permissions "${MEMBERS[$i]}" "${KINDS[$i]}" all >"$OUT_DIR/permissions_${MEMBERS[$i]}.all.xml"
done

# --- signatures ------------------------------------------------------------------------------------
# S/MIME text output, which Fast DDS reads with SMIME_read_PKCS7; -outform PEM makes participant
# creation fail with a generic error.
for xml in "$OUT_DIR"/governance_team.xml "$OUT_DIR"/governance_all.xml "$OUT_DIR"/permissions_*.xml; do
  quiet openssl smime -sign -text -in "$xml" -out "${xml%.xml}.smime" -signer "$CA_CERT" -inkey "$CA_KEY"
done
chmod 644 "$OUT_DIR"/*.xml "$OUT_DIR"/*.smime "$OUT_DIR"/*_cert.pem "$CA_CERT"

echo "$PROG: ${#MEMBERS[@]} members of team $TEAM in $OUT_DIR (partition $PARTITION," \
  "permissions $VALID_FROM .. $VALID_UNTIL UTC)"
