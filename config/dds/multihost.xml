<?xml version="1.0" encoding="UTF-8"?>
<!--
  Running tiltwin across machines: put this file on each host, say in the
  environment which interface and which other hosts to use, then start each
  process with
      -\-dds-config /path/to/this.xml      (or CYCLONEDDS_URI=file:///path)
  Multicast stays off (it is often filtered on plant networks); unicast
  discovery with ParticipantIndex auto finds the processes on each peer.
  TILTWIN_IFACE and TILTWIN_PEER_1..3 are placeholders that
  Cyclone 0.10.2 expands from the environment, so one file serves every host
  (docs/multihost.md; tests/dds/multihost_netns.sh runs it):
    TILTWIN_IFACE   the interface on the shared network (eth0, enp3s0, ...);
                    unset: the process refuses to start (${VAR:?message}).
    TILTWIN_PEER_1  address of another host; unset: refuses to start.
    TILTWIN_PEER_2  a third host, or by default 127.0.0.1 so processes on
                    this host also find each other.
    TILTWIN_PEER_3  with three hosts: 127.0.0.1 (the default), so processes
                    on this host still find each other; or a fourth host.
  More hosts: add Peer lines.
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
  </Domain>
</CycloneDDS>
