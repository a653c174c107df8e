<?xml version="1.0" encoding="UTF-8"?>
<!--
  Running tiltwin across machines: copy this file to each host, set the
  interface to the one on the network the hosts share, list every other
  host as a Peer, then start each process with
      -\-dds-config /path/to/this.xml      (or CYCLONEDDS_URI=file:///path)
  Multicast stays off (it is often filtered on plant networks); unicast
  discovery with ParticipantIndex auto finds the processes on each peer.
  TILTWIN_IFACE, TILTWIN_PEER_1 and TILTWIN_PEER_2 are placeholders that
  Cyclone expands from the environment (${VAR}), so one file serves every
  host: see docs/multihost.md.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${TILTWIN_IFACE}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="${TILTWIN_PEER_1}"/>
        <Peer Address="${TILTWIN_PEER_2:-127.0.0.1}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
