<?xml version="1.0" encoding="UTF-8"?>
<!-- Eclipse Cyclone DDS 0.10 on loopback only, interoperating with CORT's Fast DDS processes under a
     UDPv4 127.0.0.1 profile with unicast discovery (docs/dds-interface.md, "Talking to CORT from
     another DDS"). Use it with CYCLONEDDS_URI=file:///path/to/cyclonedds-loopback.xml.
     - Interfaces/lo, AllowMulticast false: discovery and data go only through 127.0.0.1, also where
       lo lacks the MULTICAST flag (the default on Linux, and in a fresh network namespace).
     - ParticipantIndex auto: without multicast, peers find each other at the RTPS well-known
       ports of (domain, participant index); "none" (0.10's default) uses random ports instead.
     - Peers 127.0.0.1: SPDP goes to the well-known ports of indices 0..MaxAutoParticipantIndex-1
       (9 by default) on this host; Fast DDS's initial peers reach Cyclone's index the same way.
     - GenerateKeyhash: key hashes tell Fast DDS 2.9 which reader or participant a "deleted"
       message is about; without them it did not notice a Cyclone reader exit, and cort-tracker
       waited 5 s at exit for that reader's acknowledgments (measured). -->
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
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <GenerateKeyhash>true</GenerateKeyhash>
    </Internal>
  </Domain>
</CycloneDDS>
