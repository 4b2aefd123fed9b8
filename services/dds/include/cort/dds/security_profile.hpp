#pragma once
// A DDS Security profile: the directory deploy/security/make-security.sh writes for one role
// (deploy/security/README.md), everything one participant needs to authenticate, be allowed
// and encrypt with Fast DDS's builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC):
//
//   identity_ca.pem     the CA that signs every identity (trusted for authentication)
//   cert.pem, key.pem   this participant's identity: its certificate and private key
//   permissions_ca.pem  the CA that signs governance and permissions
//   governance.p7s      the domain's rules (S/MIME signed by permissions_ca.pem)
//   permissions.p7s     what this identity may publish and subscribe (signed likewise)
//
// A process takes it as `--security DIR`, else the CORT_SECURITY environment variable, else it
// runs unsecured (common/app common_options.hpp, Participant).

#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace cort::dds {

// The profile directory for `requested`: itself when not empty, else $CORT_SECURITY, else ""
// (no security).
std::string resolveSecurityDir(const std::string& requested = {});

// Checks the six files of the profile in `dir` with OpenSSL as Fast DDS will read them (each one
// readable and parsable, the key that of the certificate, the certificate signed by the identity
// CA, both documents' signatures by the permissions CA), then sets the dds.sec.* properties
// naming them (file:///absolute/path URIs) on `qos`, replacing any a profile set. Returns the
// certificate's subject (RFC 2253, as a permissions grant names it). Throws std::runtime_error
// naming the file and what is wrong with it.
// What it does not check, Fast DDS refuses at participant creation without saying why (2.9 drops
// the reason unless a security logging plugin is set): a grant for that subject, valid now, for
// the domain; a governance rule for the domain.
std::string applySecurityProfile(const std::string& dir, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace cort::dds
