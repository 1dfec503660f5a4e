<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 configuration every rendezvous process runs with
     (the launcher and the tests set CYCLONEDDS_URI to this file): loopback
     only, no multicast, unicast discovery to 127.0.0.1. Never point a
     deployment of this project at another interface. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="false" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Above processes + 1 (0.10.2 is off by one): a simulator, up to 16
           agents and tools, twice over for two deployments side by side. -->
      <MaxAutoParticipantIndex>48</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <Internal>
      <Watermarks>
        <WhcHigh>8MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
