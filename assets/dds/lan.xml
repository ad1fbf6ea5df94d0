<?xml version="1.0" encoding="utf-8"?>
<!-- A LAN match: Cyclone picks the first real interface and discovers peers by multicast.
     Use it with CYCLONEDDS_URI=file://$PWD/assets/dds/lan.xml (docs/protocol.md). Where the
     network drops multicast, list the hosts under Discovery/Peers instead. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
