<?xml version="1.0" encoding="UTF-8"?>
<!--
  CORT loopback-only Fast DDS profile: no DDS traffic leaves this host, discovery included.
  Every test, tools/bench-pipeline.sh and tools/demo.sh run on it (deploy/dds/README.md).

    export FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/loopback.xml

  - UDPv4 only on 127.0.0.1 (interface whitelist): every socket is bound to 127.0.0.1.
    Discovery goes over it, unicast.
  - Shared memory (Fast DDS's default SHM transport) carries the data between the processes, as
    with Fast DDS's default transports: over UDP alone one hop took about 75 us more at p50 at
    10 Hz (cort-ping, deploy/dds/README.md). SHM never leaves the host. Fast DDS uses it only
    for data here: the discovery locators are the UDP ones below.
  - segment_size 8 MiB: each participant's shared-memory segment, allocated in full in
    /dev/shm. A raw 1280x720 bgr8 image (cort/images, 2.76 MB) needs one of at least that size
    and a few in flight: with Fast DDS's 512 KiB a hop took 32-42 ms at p50, with 8 MiB about
    2 ms (cort-ping --payload image, deploy/dds/README.md). Small messages do not care.
  - No multicast: a user-given metatraffic unicast locator replaces Fast DDS's default discovery
    locators (which include the multicast group 239.255.0.1), and the initial peers replace its
    default multicast peer. Participants find each other by unicast to 127.0.0.1.
  - maxInitialPeersRange 32: an initial peer without a port stands for the discovery ports of
    participant ids 0..31 of the domain on that host, and a participant announces itself to all
    of them. The pipeline needs 8 (cort-replay, cort-tracker, cort-record, three cort-solver, a
    test process with two participants). Two participants that both got an id of 32 or more
    (more than 32 in one domain on one host) would never find each other: raise it then.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>cort_udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>cort_shm</transport_id>
      <type>SHM</type>
      <segment_size>8388608</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="cort_loopback" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>cort_shm</transport_id>
        <transport_id>cort_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
