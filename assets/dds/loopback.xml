<?xml version="1.0" encoding="utf-8"?>
<!-- kenka's default DDS configuration: local play and tests stay on the loopback interface, no
     multicast; up to 50 participants a host per domain; a participant that stops sending (a
     killed client) is dropped after 2 s rather than Cyclone's default 10 s. For a LAN, see
     lan.xml and docs/protocol.md. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
