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
      <!-- The participants a host may have on a domain: 48 took a simulator
           and 47 agents, the 49th found no free index. Two deployments of
           16 agents side by side, with their tools; the launcher refuses a
           team that could not fit alone (kShippedConfigParticipants in
           transport/dds.h). -->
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
