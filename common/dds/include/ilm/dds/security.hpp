#pragma once
// DDS-Security: the files of one member of a team, a check of those files that
// names the file and the reason, and the participant properties that turn the builtin plugins on.
//
// Why a check of our own: Fast DDS 2.9 reports every bad security file (missing, expired, signed
// by another CA, subject_name not in RFC 2253 order, ...) with the same "Cannot create participant
// due to initialization error". check_security_files() finds the same faults
// with OpenSSL first, so that a service can say which file is wrong and why.
//
// The files are those deploy/security/make-certs.sh writes; see that script for the grants.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

namespace ilm::dds {

/// Plain file paths (no file:// prefix) of the six files a secured participant needs.
struct SecurityFiles {
  std::string identity_ca;           ///< CA that signs every member certificate (PEM)
  std::string identity_certificate;  ///< this member's certificate, subject CN=<member>,O=<team>
  std::string private_key;           ///< this member's private key (PEM, unencrypted)
  std::string permissions_ca;        ///< CA that signs governance and permissions (PEM)
  std::string governance;            ///< signed governance document (S/MIME)
  std::string permissions;           ///< signed permissions document of this member (S/MIME)
};

/// The files of `member` in a directory written by make-certs.sh. `all_topics` selects the
/// governance that protects every topic (governance_all.smime, permissions_<member>.all.smime)
/// instead of only team/* (governance_team.smime, permissions_<member>.smime).
SecurityFiles security_files_for(const std::string& dir, const std::string& member, bool all_topics);

/// Throws std::runtime_error naming the file and the reason when Fast DDS would refuse the files:
/// a file missing or unreadable; a certificate not parseable, expired or not yet valid; the
/// identity certificate not signed by the identity CA; the private key not matching it; governance
/// or permissions not an S/MIME document signed by the permissions CA (a plain XML file is
/// rejected as unsigned); no permissions grant whose subject_name equals the certificate's subject
/// in RFC 2253 form; that grant's validity window expired or not begun.
void check_security_files(const SecurityFiles& files);

/// Sets the participant properties of the builtin plugins (PKI-DH authentication,
/// Access-Permissions access control, AES-GCM-GMAC cryptography) with file:// URIs of the absolute
/// paths of `files`. Replaces earlier values of the same properties.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace ilm::dds
