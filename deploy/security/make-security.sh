#!/usr/bin/env bash
# Makes everything DDS Security needs for a CORT deployment, with OpenSSL 3 and nothing else:
# a CA, one identity per role, the governance document and each role's permissions, signed.
#
#   deploy/security/make-security.sh [--days N] [--domains MIN-MAX] OUTDIR
#
# OUTDIR/ca/ holds the CA (ca.key.pem is the secret that signs everything: keep it off the
# hosts); OUTDIR/<role>/ is one role's security profile, everything one process needs and no CA
# key, given to it as `--security OUTDIR/<role>` (or CORT_SECURITY=OUTDIR/<role>):
#   identity_ca.pem  permissions_ca.pem  governance.p7s  cert.pem  key.pem  permissions.p7s
# (and the unsigned governance.xml / permissions.xml, for reading). deploy/security/README.md
# says which role is which process, what the governance protects and why.
#
# Idempotent: what exists and is still valid is kept (the CA and every key are made once); a
# certificate not signed by OUTDIR's CA is issued again; a document is signed again only when its
# text changed. Runs offline (no downloads). Never writes outside OUTDIR.
set -euo pipefail
umask 077

usage() {
  cat <<'EOF'
usage: make-security.sh [--days N] [--domains MIN-MAX] OUTDIR
  OUTDIR           where to write (created if missing): ca/, governance.*, one directory per role
  --days N         validity of the CA and certificates, and of the permissions (default 3650)
  --domains A-B    DDS domain ids the governance and permissions cover (default 0-232)
Roles: camera detector reid replay tracker solver recorder viewer ping
EOF
}

days=3650
domain_min=0
domain_max=232
out=""
while (($#)); do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --days) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]{0,4}$ ]] || { echo "make-security: --days needs a whole number of days" >&2; exit 2; }
            days=$2; shift 2 ;;
    --domains) [[ $# -ge 2 && "$2" =~ ^([0-9]{1,3})-([0-9]{1,3})$ ]] || { echo "make-security: --domains needs MIN-MAX, e.g. 0-232" >&2; exit 2; }
               domain_min=${BASH_REMATCH[1]}; domain_max=${BASH_REMATCH[2]}; shift 2
               ((10#$domain_min <= 10#$domain_max && 10#$domain_max <= 232)) || { echo "make-security: --domains: need MIN <= MAX <= 232" >&2; exit 2; }
               domain_min=$((10#$domain_min)); domain_max=$((10#$domain_max)) ;;
    -*) echo "make-security: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) [[ -z "$out" ]] || { echo "make-security: one OUTDIR only" >&2; exit 2; }
       out=$1; shift ;;
  esac
done
[[ -n "$out" ]] || { usage >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-security: openssl not found (Debian: apt-get install openssl)" >&2; exit 1; }

# What each role publishes and subscribes: exactly the topics its process uses
# (docs/dds-interface.md). fnmatch patterns: `*` in a topic name also matches '/'.
declare -A PUBLISH SUBSCRIBE
ROLES=(camera detector reid replay tracker solver recorder viewer ping status)
PUBLISH[camera]="cort/images";                         SUBSCRIBE[camera]=""
PUBLISH[detector]="cort/detections cort/health";       SUBSCRIBE[detector]="cort/images"
PUBLISH[reid]="cort/embeddings cort/health";           SUBSCRIBE[reid]="cort/images cort/detections cort/embedding_requests"
PUBLISH[replay]="cort/detections cort/embeddings cort/health"; SUBSCRIBE[replay]=""
PUBLISH[tracker]="cort/tracks cort/tracks/refined cort/tracker_config cort/solver_status cort/group/*/frames cort/embedding_requests cort/health"
SUBSCRIBE[tracker]="cort/detections cort/embeddings cort/solver_status cort/group/*/tracks cort/group/*/state"
PUBLISH[solver]="cort/group/*/tracks cort/group/*/state cort/solver_status cort/health"
SUBSCRIBE[solver]="cort/tracker_config cort/group/*/frames"
PUBLISH[recorder]="cort/health";                       SUBSCRIBE[recorder]="cort/tracks cort/tracks/refined cort/tracker_config"
PUBLISH[viewer]="";                                    SUBSCRIBE[viewer]="cort/tracks cort/tracks/refined cort/tracker_config cort/images"
PUBLISH[status]="";                                    SUBSCRIBE[status]="cort/health"
PUBLISH[ping]="cort/ping";                             SUBSCRIBE[ping]="cort/ping"

mkdir -p "$out/ca"
out=$(cd "$out" && pwd)
ca_key="$out/ca/ca.key.pem"
ca_cert="$out/ca/ca.pem"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

say() { echo "make-security: $*"; }

# Replaces `dest` by `src` only when they differ (keeps timestamps and signatures otherwise).
install_if_changed() {
  local src=$1 dest=$2
  if ! cmp -s "$src" "$dest" 2>/dev/null; then cp "$src" "$dest"; return 0; fi
  return 1
}

# --- the CA: one, for identities and for permissions. digitalSignature: it signs the governance
# and permissions documents too, and S/MIME verification (OpenSSL, Fast DDS) checks that usage. ---
if [[ ! -s "$ca_key" || ! -s "$ca_cert" ]] || ! openssl x509 -in "$ca_cert" -noout -checkend 0 >/dev/null 2>&1; then
  openssl req -x509 -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -keyout "$ca_key" -out "$ca_cert" -days "$days" -subj "/O=CORT/CN=CORT CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2>/dev/null
  say "made the CA $ca_cert"
fi

# An S/MIME signature of `xml` by the CA in `p7s`, made again when the text changed, the
# signature is missing or it does not verify with the current CA.
sign() {
  local xml=$1 p7s=$2
  if [[ -s "$p7s" ]] &&
     openssl smime -verify -text -in "$p7s" -CAfile "$ca_cert" -out "$tmp/verified" 2>/dev/null >/dev/null &&
     cmp -s <(tr -d '\r' <"$tmp/verified") "$xml"; then
    return 0
  fi
  openssl smime -sign -text -in "$xml" -out "$p7s" -signer "$ca_cert" -inkey "$ca_key"
  say "signed $p7s"
}

# --- governance: who may join, and what is protected (README.md: why these kinds) -------------
topic_rule() {
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
}
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- CORT's DDS Security governance, made by deploy/security/make-security.sh: every participant
     authenticated and allowed by its permissions; discovery, liveliness and every topic's
     submessages and data encrypted. No RTPS-level protection: Fast DDS 2.9.1 aborts on it
     (deploy/security/README.md says why, and why that is enough). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
  topic_rule "cort/*"
  echo "        <!-- Any other topic: access-controlled as well, so only an explicit grant allows it. -->"
  topic_rule "*"
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$tmp/governance.xml"
install_if_changed "$tmp/governance.xml" "$out/governance.xml" && say "wrote $out/governance.xml" || true
sign "$out/governance.xml" "$out/governance.p7s"

# --- one identity and one permissions document per role ---------------------------------------
iso_date() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }
topics_xml() {
  local topic
  for topic in $1; do printf '              <topic>%s</topic>\n' "$topic"; done
}

for role in "${ROLES[@]}"; do
  dir="$out/$role"
  mkdir -p "$dir"
  if [[ ! -s "$dir/key.pem" ]]; then
    openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/key.pem" 2>/dev/null
    rm -f "$dir/cert.pem"
  fi
  if [[ ! -s "$dir/cert.pem" ]] ||
     ! openssl verify -CAfile "$ca_cert" "$dir/cert.pem" >/dev/null 2>&1 ||
     ! cmp -s <(openssl x509 -in "$dir/cert.pem" -noout -pubkey) <(openssl pkey -in "$dir/key.pem" -pubout); then
    openssl req -new -key "$dir/key.pem" -subj "/O=CORT/CN=cort-$role" -out "$tmp/$role.csr"
    printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$tmp/ext"
    openssl x509 -req -in "$tmp/$role.csr" -CA "$ca_cert" -CAkey "$ca_key" -set_serial "0x$(od -An -tx1 -N16 /dev/urandom | tr -d ' \n')" \
      -days "$days" -sha256 -extfile "$tmp/ext" -out "$dir/cert.pem" 2>/dev/null
    say "issued $dir/cert.pem"
  fi
  # One call for the subject (RFC 2253, as Fast DDS matches a grant) and the validity dates.
  { read -r subject; read -r not_before; read -r not_after; } < <(
    openssl x509 -in "$dir/cert.pem" -noout -subject -startdate -enddate -nameopt RFC2253 | cut -d= -f2-)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of CORT's $role role, made by deploy/security/make-security.sh: exactly the
     topics it publishes and subscribes, everything else denied. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="cort-$role">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$(iso_date "$not_before")</not_before>
        <not_after>$(iso_date "$not_after")</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
        </domains>
EOF
    if [[ -n "${PUBLISH[$role]}" ]]; then
      printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' "$(topics_xml "${PUBLISH[$role]}")"
    fi
    if [[ -n "${SUBSCRIBE[$role]}" ]]; then
      printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' "$(topics_xml "${SUBSCRIBE[$role]}")"
    fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$tmp/permissions.xml"
  install_if_changed "$tmp/permissions.xml" "$dir/permissions.xml" && say "wrote $dir/permissions.xml" || true
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  for f in identity_ca permissions_ca; do install_if_changed "$ca_cert" "$dir/$f.pem" || true; done
  install_if_changed "$out/governance.p7s" "$dir/governance.p7s" || true
  chmod 600 "$dir/key.pem"
done
say "profiles in $out: ${ROLES[*]} (give a process --security $out/ROLE)"
