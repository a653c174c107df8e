<?xml version="1.0" encoding="UTF-8"?>
<!--
  multihost.xml with DDS Security, for operators who keep everything in one
  configuration file rather than passing -\-security DIR/ROLE (both give the
  same Cyclone configuration; docs/security.md). Start each process with
      -\-dds-config /path/to/this.xml      (or CYCLONEDDS_URI=file:///path)
  and, besides TILTWIN_IFACE and TILTWIN_PEER_1..3 (multihost.xml),
    TILTWIN_IDENTITY  the absolute path of this process's identity folder,
                      made by scripts/pki.sh (e.g. /etc/tiltwin/pki/plant);
                      unset: the process refuses to start.
  Do not set TILTWIN_SECURITY as well: that adds the same element again.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${TILTWIN_IFACE:?must name the network interface (docs/multihost.md)}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="${TILTWIN_PEER_1:?must be the address of another host (docs/multihost.md)}"/>
        <Peer Address="${TILTWIN_PEER_2:-127.0.0.1}"/>
        <Peer Address="${TILTWIN_PEER_3:-127.0.0.1}"/>
      </Peers>
    </Discovery>
    <Security>
      <Authentication>
        <IdentityCA>file:${TILTWIN_IDENTITY:?must be the identity folder (docs/security.md)}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${TILTWIN_IDENTITY}/identity.pem</IdentityCertificate>
        <PrivateKey>file:${TILTWIN_IDENTITY}/identity.key</PrivateKey>
        <CRL>file:${TILTWIN_IDENTITY}/crl.pem</CRL>
      </Authentication>
      <AccessControl>
        <PermissionsCA>file:${TILTWIN_IDENTITY}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${TILTWIN_IDENTITY}/governance.p7s</Governance>
        <Permissions>file:${TILTWIN_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic/>
    </Security>
  </Domain>
</CycloneDDS>
