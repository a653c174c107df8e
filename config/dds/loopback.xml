<?xml version="1.0" encoding="UTF-8"?>
<!--
  tiltwin's default DDS configuration: everything stays on this host.

  This is the same XML that the processes build in when no configuration is
  given (idl/tw_dds.c holds the authoritative copy; tests/dds checks the two
  agree). Point CYCLONEDDS_URI or -/-dds-config at a copy to change it, or use
  config/dds/multihost.xml as the model for running across machines.

  - Interface lo only, no multicast: nothing leaves the host.
  - Unicast discovery to 127.0.0.1: with multicast off, peers must be listed.
  - ParticipantIndex auto: each participant takes a free index, so unicast
    discovery knows which ports to probe; MaxAutoParticipantIndex 100 leaves
    room for 100 processes on one host (Cyclone's default of 9 caps it at ~10).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
